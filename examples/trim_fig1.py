# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's Fig. 1: trimmed D-NURBS surfaces deformed by a spring (§7.2).

    freecadcmd examples/trim_fig1.py       simulate both examples; write the snapshots
                                            (BREP), out/trim_fig1/trim_fig1_a.FCStd, _b.FCStd
                                            and a summary
    freecad examples/trim_fig1.py          (under Xvfb) also render trim_fig1_a.png, _b.png

(a) a triangular surface trimmed by three linear D-NURBS curves of 4 control points;
(b) an annular surface trimmed by two circular D-NURBS curves of 25 control points.
Each row of the pictures shows the snapshots of the motion from rest (left) to
equilibrium (right); the orange ball is the spring's target.
DNURBS_EXAMPLE_OUT sets the output folder (default out/trim_fig1).
"""

import os

import FreeCAD

SPACING = 120.0  # mm between snapshots in the document


def output_dir():
    return os.path.abspath(os.environ.get("DNURBS_EXAMPLE_OUT", os.path.join("out", "trim_fig1")))


def build(out_dir):
    """Run both examples: ({tag: document}, lines describing what was written)."""
    from DNurbsWorkbench.geometry import trim_fig1

    os.makedirs(out_dir, exist_ok=True)
    docs, lines = {}, []
    for tag, example in (("a", trim_fig1.triangle), ("b", trim_fig1.annulus)):
        result = example()
        docs[tag] = document(tag, result, out_dir)
        stats, energy = result["trim"], result["energy"][-1]
        lines.append(
            f"Fig. 1({tag}): {stats['elements_cut']} cut + {stats['elements_inside']} inside "
            f"elements ({stats['elements_outside']} outside), {stats['quadrature_points']} "
            f"quadrature points, {stats['active_control_points']} control points carry "
            f"material ({stats['outside_control_points']} held outside); after "
            f"{result['steps'][-1]} steps: potential energy {energy['potential']:.4g}, kinetic "
            f"{energy['kinetic']:.3g}, spring gap {result['spring_gap']:.3g} mm")
    lines.append(f"wrote {out_dir}/trim_fig1_[ab].FCStd and the snapshots fig1*_step*.brep")
    return docs, lines


def document(tag, result, out_dir):
    """A document with the snapshots side by side and the spring's target; saved."""
    import Part

    doc = FreeCAD.newDocument(f"TrimFig1{tag}")
    for k, (step, face) in enumerate(zip(result["steps"], result["faces"])):
        if not face.isValid():
            raise RuntimeError(f"Fig. 1({tag}): the face after {step} steps is not valid")
        shown = face.copy()
        shown.translate(FreeCAD.Vector(k * SPACING, 0, 0))
        doc.addObject("Part::Feature", f"Step{step}").Shape = shown
        face.exportBrep(os.path.join(out_dir, f"fig1{tag}_step{step:03d}.brep"))
    target = FreeCAD.Vector(*result["spring_target"])
    target.x += (len(result["faces"]) - 1) * SPACING
    doc.addObject("Part::Feature", "Target").Shape = Part.makeSphere(2.0, target)
    path = os.path.join(out_dir, f"trim_fig1_{tag}.FCStd")
    for stale in (path, path + "1"):
        if os.path.exists(stale):
            os.remove(stale)
    doc.saveAs(path)
    return doc


def render(docs, out_dir):
    import FreeCADGui

    lines = []
    for tag, doc in docs.items():
        for obj in doc.Objects:
            obj.ViewObject.ShapeColor = (0.94, 0.54, 0.14) if obj.Name == "Target" else (0.35, 0.55, 0.9)
        view = FreeCADGui.getDocument(doc.Name).ActiveView
        view.setCameraOrientation(FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 55))  # from the front, above
        view.fitAll()
        png = os.path.join(out_dir, f"trim_fig1_{tag}.png")
        view.saveImage(png, 1600, 500, "White")
        lines.append(f"wrote {png}")
    return lines


def main():
    from DNurbsWorkbench.script_run import run_and_exit

    def job():
        docs, lines = build(output_dir())
        return lines + render(docs, output_dir()) if FreeCAD.GuiUp else lines
    run_and_exit("trim_fig1", job)


main()
