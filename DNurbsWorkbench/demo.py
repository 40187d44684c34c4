# SPDX-License-Identifier: GPL-3.0-or-later
"""The sculpt demo: a D-NURBS surface sculpted with springs from a sample B-spline face
(`make demo` runs the rounding demo, gui/round_demo.py; the README shows this one).

Run as a FreeCAD script, in two passes:

    freecadcmd DNurbsWorkbench/demo.py      builds out/demo.FCStd and out/demo.step
    freecad DNurbsWorkbench/demo.py         (under Xvfb) renders out/demo.FCStd to out/demo.png

DNURBS_DEMO_OUT sets the output folder (default: out/ in the current folder).
Imported as a module (DNurbsWorkbench.demo) it runs nothing: call build() or render().
"""

import os

import FreeCAD

# (u, v, target mm, stiffness): three springs pulling the waved patch into a ridge
# and a dip, on the sample's parameter domain [0, 3] x [0, 3].
DEMO_SPRINGS = ((1.0, 1.5, (30.0, 40.0, 30.0), 200.0),
                (2.0, 1.5, (70.0, 40.0, 30.0), 200.0),
                (1.5, 0.6, (50.0, 12.0, -15.0), 100.0))
IMAGE_SIZE = (1200, 800)


def output_dir():
    return os.path.abspath(os.environ.get("DNURBS_DEMO_OUT", "out"))


def build(out_dir):
    """Make the document, the STEP file; return lines describing what was done."""
    import DNurbsWorkbench as dn
    from DNurbsWorkbench import samples

    os.makedirs(out_dir, exist_ok=True)
    doc = FreeCAD.newDocument("DNurbsDemo")
    patch = doc.addObject("Part::Feature", "WavyPatch")
    patch.Shape = samples.sample_shape("wavy_patch.brep")
    sculpt = dn.makeSculpt(patch, "Face1")
    sculpt.SpringU = [s[0] for s in DEMO_SPRINGS]
    sculpt.SpringV = [s[1] for s in DEMO_SPRINGS]
    sculpt.SpringTarget = [FreeCAD.Vector(*s[2]) for s in DEMO_SPRINGS]
    sculpt.SpringStiffness = [s[3] for s in DEMO_SPRINGS]
    sculpt.BoundaryVMin = sculpt.BoundaryVMax = "Free"
    doc.recompute()
    if not sculpt.isValid():
        raise RuntimeError(f"the demo feature did not recompute: {sculpt.getStatusString()}")
    fcstd = os.path.join(out_dir, "demo.FCStd")
    step = os.path.join(out_dir, "demo.step")
    for stale in (fcstd, fcstd + "1"):  # FreeCAD keeps the previous file as .FCStd1
        if os.path.exists(stale):
            os.remove(stale)
    doc.saveAs(fcstd)
    sculpt.Shape.exportStep(step)
    surface = sculpt.Shape.Faces[0].Surface
    lines = [
        f"sample face: resources/samples/wavy_patch.brep ({surface.NbUPoles} x "
        f"{surface.NbVPoles} poles, bicubic)",
        f"D-NURBS surface: {len(DEMO_SPRINGS)} springs, u sides fixed, v sides free",
        f"relaxed: {sculpt.Status}",
        f"area {patch.Shape.Area:.1f} mm^2 -> {sculpt.Shape.Area:.1f} mm^2",
        f"wrote {fcstd}",
        f"wrote {step}",
    ]
    FreeCAD.closeDocument(doc.Name)
    return lines


def render(out_dir):
    """Open the demo document in the GUI and save its 3D view as demo.png."""
    import FreeCADGui

    fcstd = os.path.join(out_dir, "demo.FCStd")
    png = os.path.join(out_dir, "demo.png")
    doc = FreeCAD.openDocument(fcstd)
    source = doc.getObject("WavyPatch")
    source.ViewObject.Visibility = True
    source.ViewObject.ShapeColor = (0.75, 0.75, 0.75)
    source.ViewObject.Transparency = 60
    sculpt = doc.getObject("Sculpt")
    sculpt.ViewObject.ShapeColor = (0.35, 0.55, 0.9)
    show_springs(doc, sculpt)
    view = FreeCADGui.getDocument(doc.Name).ActiveView
    view.viewIsometric()
    view.fitAll()
    view.saveImage(png, IMAGE_SIZE[0], IMAGE_SIZE[1], "White")
    return [f"wrote {png} (blue: the D-NURBS surface, grey: the sample face, orange: the spring targets)"]


def show_springs(doc, sculpt):
    """Orange balls at the spring targets, joined to their material points (render only)."""
    import Part

    face = sculpt.Shape.Faces[0]
    for k, (u, v, target) in enumerate(zip(sculpt.SpringU, sculpt.SpringV, sculpt.SpringTarget)):
        ball = doc.addObject("Part::Feature", f"Target{k + 1}")
        ball.Shape = Part.makeSphere(2.0, target)
        ball.ViewObject.ShapeColor = (0.94, 0.54, 0.14)
        point = face.valueAt(u, v)
        if (point - target).Length > 1e-6:
            line = doc.addObject("Part::Feature", f"Spring{k + 1}")
            line.Shape = Part.makeLine(point, target)
            line.ViewObject.LineColor = (0.94, 0.54, 0.14)
            line.ViewObject.LineWidth = 3.0


def main():
    from DNurbsWorkbench.script_run import run_and_exit
    out_dir = output_dir()
    run_and_exit("demo", lambda: render(out_dir) if FreeCAD.GuiUp else build(out_dir))


# FreeCAD runs a script file under its base name ("demo"), never as "__main__".
if __name__ != "DNurbsWorkbench.demo":
    main()
