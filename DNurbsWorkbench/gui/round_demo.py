# SPDX-License-Identifier: GPL-3.0-or-later
"""The rounding demo (issue 5 item 8): round the sample bracket, compare with Part Fillet.

Run as a FreeCAD script, in two passes (as ``make demo`` runs DNurbsWorkbench/demo.py):

    freecadcmd DNurbsWorkbench/gui/round_demo.py    out/demo.FCStd, out/demo.step,
                                                    out/demo_curvature.png, the table
    freecad DNurbsWorkbench/gui/round_demo.py       (under Xvfb) out/demo.png

DNURBS_DEMO_OUT sets the output folder (default: out/ in the current folder).
Imported as a module it runs nothing: call build() or render().  (FreeCAD runs the file
as a top-level script, so it imports the package absolutely.)
"""

import os

import FreeCAD

SAMPLE = "round_bracket.brep"
RADIUS = 2.5
IMAGE_SIZE = (1200, 800)


def output_dir():
    return os.path.abspath(os.environ.get("DNURBS_DEMO_OUT", "out"))


def bracket_edges(shape):
    """Names of the five edges the demo rounds (see tests/geometry/corpus.py)."""
    V = FreeCAD.Vector

    def where(test):
        return ["Edge%d" % (i + 1) for i, e in enumerate(shape.Edges) if test(e)]

    def circle(e, radius):
        return (not e.Degenerated and e.isClosed() and hasattr(e.Curve, "Radius") and
                abs(e.Curve.Radius - radius) < 1e-9)
    names = (where(lambda e: (e.CenterOfMass - V(6, 20, 6)).Length < 1e-6) +
             where(lambda e: (e.CenterOfMass - V(0, 20, 0)).Length < 1e-6) +
             where(lambda e: circle(e, 7) and abs(e.CenterOfMass.z - 6) < 1e-6) +
             where(lambda e: circle(e, 7) and abs(e.CenterOfMass.z - 14) < 1e-6) +
             where(lambda e: circle(e, 5) and abs(e.CenterOfMass.x - 6) < 1e-6))
    if len(names) != 5:
        raise RuntimeError("the sample bracket is not the expected part (%s)" % names)
    return names


def continuity_rows(base, result, radius):
    """[(seam, gap, angle, r_dk)] for every smooth seam of ``result``'s new faces."""
    from DNurbsWorkbench.geometry.continuity import new_faces, shape_seams
    rows = []
    for s in shape_seams(result, new_faces(base, result), samples=64, radius=radius):
        if s["smooth"]:
            rows.append(("Face%d|Face%d" % s["faces"], s["gap"], s["angle"], s["r_dk"]))
    return rows


def curvature_profile(shape, y=20.0, corner=(6.0, 6.0), reach=6.0, samples=400):
    """(arc length, kappa) across the inner corner of the L in the plane y = const.

    The plane is square to the corner edge, so the section's curvature is the
    normal curvature across the blend.  Returns arrays from the plate's top face,
    over the blend, up the wall.
    """
    import numpy as np
    pieces = shape.slice(FreeCAD.Vector(0, 1, 0), y)
    cx, cz = corner
    points = []
    for wire in pieces:
        for edge in wire.Edges:
            first, last = edge.ParameterRange
            for t in np.linspace(first, last, samples):
                p = edge.valueAt(t)
                if p.x <= cx + reach and p.z <= cz + reach and p.x >= cx - 1e-9 and \
                        p.z >= cz - 1e-9:
                    points.append((p.x, p.z, edge.curvatureAt(t)))
    # order along the section: from the plate (far along x) round to the wall (high z)
    points.sort(key=lambda q: np.arctan2(q[1] - cz - reach, q[0] - cx - reach))
    xyz = np.array(points)
    steps = np.hypot(np.diff(xyz[:, 0]), np.diff(xyz[:, 1]))
    return np.concatenate([[0.0], np.cumsum(steps)]), xyz[:, 2]


def plot_curvature(path, ours, occt, radius):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    ax.plot(occt[0], occt[1] * radius, color="#d9822b", label="Part Fillet (OCCT rolling ball, G1)")
    ax.plot(ours[0], ours[1] * radius, color="#2b6cd9", label="D-NURBS round (G2)")
    ax.set_xlabel("arc length across the inner corner of the bracket (mm)")
    ax.set_ylabel("radius x normal curvature")
    ax.set_title("Curvature across one blend (r = %g mm): a jump of 1/r against a smooth ramp"
                 % radius, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def build(out_dir):
    """Document, STEP, curvature plot and the continuity table; returns report lines."""
    import Part
    from DNurbsWorkbench import paths
    from DNurbsWorkbench.features.round import makeRound

    os.makedirs(out_dir, exist_ok=True)
    doc = FreeCAD.newDocument("DNurbsRoundDemo")
    bracket = doc.addObject("Part::Feature", "Bracket")
    bracket.Shape = Part.read(paths.sample_path(SAMPLE))
    names = bracket_edges(bracket.Shape)
    rnd = makeRound(bracket, names, RADIUS, "G2")
    if not rnd.isValid():
        raise RuntimeError("the demo round did not recompute: %s" % rnd.Status)
    fcstd = os.path.join(out_dir, "demo.FCStd")
    step = os.path.join(out_dir, "demo.step")
    for stale in (fcstd, fcstd + "1"):
        if os.path.exists(stale):
            os.remove(stale)
    doc.saveAs(fcstd)
    rnd.Shape.exportStep(step)
    fillet = bracket.Shape.makeFillet(RADIUS, [bracket.Shape.getElement(n) for n in names])
    png = os.path.join(out_dir, "demo_curvature.png")
    plot_curvature(png, curvature_profile(rnd.Shape), curvature_profile(fillet), RADIUS)
    lines = ["sample part: resources/samples/%s, edges %s, radius %g mm"
             % (SAMPLE, ", ".join(names), RADIUS),
             "D-NURBS round: %s" % rnd.Status,
             "%-14s %-13s %10s %10s %10s" % ("result", "seam", "gap mm", "angle deg", "r*dk")]
    for label, shape in (("D-NURBS G2", rnd.Shape), ("Part Fillet", fillet)):
        for seam, gap, angle, r_dk in continuity_rows(bracket.Shape, shape, RADIUS):
            lines.append("%-14s %-13s %10.1e %10.1e %10.3g" % (label, seam, gap, angle, r_dk))
    lines += ["removed volume: D-NURBS %.2f mm^3, Part Fillet %.2f mm^3"
              % (bracket.Shape.Volume - rnd.Shape.Volume, bracket.Shape.Volume - fillet.Volume),
              "wrote %s" % fcstd, "wrote %s" % step, "wrote %s" % png]
    FreeCAD.closeDocument(doc.Name)
    return lines


def render(out_dir):
    """Open the demo document in the GUI and save its 3D view as demo.png."""
    import FreeCADGui
    doc = FreeCAD.openDocument(os.path.join(out_dir, "demo.FCStd"))
    rnd = doc.getObject("Round")
    rnd.ViewObject.ShapeColor = (0.35, 0.55, 0.9)
    png = os.path.join(out_dir, "demo.png")
    view = FreeCADGui.getDocument(doc.Name).ActiveView
    view.viewIsometric()
    view.fitAll()
    view.saveImage(png, IMAGE_SIZE[0], IMAGE_SIZE[1], "White")
    return ["wrote %s (the bracket with five D-NURBS G2 blends)" % png]


def main():
    from DNurbsWorkbench.script_run import run_and_exit
    out_dir = output_dir()
    run_and_exit("demo", lambda: render(out_dir) if FreeCAD.GuiUp else build(out_dir))


# FreeCAD runs a script file under its base name ("round_demo"), never as "__main__".
if __name__ != "DNurbsWorkbench.gui.round_demo":
    main()
