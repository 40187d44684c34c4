# SPDX-License-Identifier: GPL-3.0-or-later
"""Figures 4-6 of the D-NURBS paper (§7.5) as DNurbs sweep and swing features.

Each figure is built four times side by side: (a) from the drawn generators,
(b-d) pulled by one spring on the surface (b, c) or on a generator (d), as in
the paper's interactive deformations.

    freecadcmd resources/samples/cross_section_figures.py            # prints a summary
    DNURBS_FIGURES_SAVE=/tmp/figures.FCStd freecadcmd resources/samples/cross_section_figures.py
    (in the FreeCAD GUI, run the file as a macro: the features appear in a new document;
     DNURBS_FIGURES_PNG=/tmp/fig renders /tmp/fig4.png, fig5.png, fig6.png)

From plain Python: ``/usr/bin/python3 resources/samples/cross_section_figures.py``
(FreeCAD's lib folder is added to sys.path).
"""

import os
import sys

try:
    import FreeCAD
except ImportError:
    sys.path.append("/usr/lib/freecad/lib")
    import FreeCAD

if "DNurbsWorkbench" not in sys.modules:
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import Part  # noqa: E402

import DNurbsWorkbench as dn  # noqa: E402
from DNurbsWorkbench.geometry import _paper_figures as figures  # noqa: E402

V = FreeCAD.Vector
SPACING = 30.0  # mm between the variants of one figure

# (figure, make function, generator builder, variants). A variant is a dict of
# properties, plus "spring": (u, v, offset from the drawn point, stiffness) on the
# surface, or "pull": (role, u, offset, stiffness) on the profile or trajectory.
FIGURES = (
    ("Fig4", dn.makeSweep, figures.figure4, (
        {},
        {"TrajectoryFixed": [0], "spring": (0.25, 0.6, (4.0, -4.0, 0.0), 20.0)},
        {"TrajectoryFixed": [0], "spring": (0.0, 1.0, (0.0, 0.0, 6.0), 20.0)},
        {"TrajectoryFixed": [0, 4], "pull": ("Trajectory", 0.5, (-4.0, 3.0, 0.0), 20.0)},
    )),
    ("Fig5", dn.makeSwing, figures.figure5, (
        {},
        {"TrajectoryHeldU": [0.0, 0.5], "spring": (0.0, 0.25, (0.0, 1.5, 0.0), 10.0)},
        {"TrajectoryHeldU": [0.0, 0.5], "ProfileHeldU": [0.75],
         "spring": (0.25, 0.75, (0.0, 0.0, 1.5), 10.0)},
        {"TrajectoryHeldU": [0.0, 0.5], "ProfileFixed": [0, 1],
         "pull": ("Profile", 0.5, (-0.8, 0.0, 0.0), 40.0)},
    )),
    ("Fig6", dn.makeSwing, figures.figure6, (
        {},
        {"ProfileHeldU": [0.0], "spring": (1.0, 0.0, (2.0, 0.0, 1.0), 10.0)},
        {"ProfileHeldU": [0.0], "TrajectoryHeldU": [0.5], "spring": (0.7, 0.25, (0.0, 2.0, 0.0), 10.0)},
        {"ProfileHeldU": [0.0, 1.0], "pull": ("Profile", 0.5, (1.5, 0.0, 0.0), 10.0)},
    )),
)


def add_curve(doc, name, curve, offset):
    obj = doc.addObject("Part::Feature", name)
    shape = curve.toShape()
    shape.translate(offset)
    obj.Shape = shape
    return obj


def build(doc):
    """Add every figure's variants to ``doc``; return {figure: [feature, ...]}."""
    made = {}
    for row, (figure, make, generators, variants) in enumerate(FIGURES):
        made[figure] = []
        for column, variant in enumerate(variants):
            offset = V(SPACING * column, SPACING * row, 0.0) if make is dn.makeSweep else V(0, 0, 0)
            profile, trajectory = generators()
            label = "%s%s" % (figure, "abcd"[column])
            p = add_curve(doc, label + "Profile", profile, offset)
            t = add_curve(doc, label + "Trajectory", trajectory, offset)
            properties = {k: v for k, v in variant.items() if k not in ("spring", "pull")}
            if make is dn.makeSwing:
                properties["Axes"] = FreeCAD.Placement(V(SPACING * column, SPACING * row, 0.0),
                                                       FreeCAD.Rotation())
                p.Placement = t.Placement = properties["Axes"]
            obj = make(p, t, name=label, **properties)
            if "spring" in variant:
                _pull(obj, *variant["spring"])
            if "pull" in variant:
                _pull_generator(obj, {"Profile": p, "Trajectory": t}, *variant["pull"])
            made[figure].append(obj)
    doc.recompute()
    return made


def _pull(obj, u, v, offset, stiffness):
    """A surface spring from (u, v) to the drawn point moved by ``offset``."""
    face = [f for f in obj.Shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0]
    obj.SpringU, obj.SpringV = [u], [v]
    obj.SpringTarget = [face.Surface.value(u, v) + V(*offset)]
    obj.SpringStiffness = [stiffness]
    obj.recompute()


def _pull_generator(obj, sources, role, u, offset, stiffness):
    """A spring on generator ``role`` from its point at u to that point moved by ``offset``."""
    from DNurbsWorkbench.geometry.generators import Generator
    drawn = Generator(sources[role].Shape.Edges, role).curve.evaluate(u)
    setattr(obj, role + "SpringU", [u])
    setattr(obj, role + "SpringTarget", [V(*drawn) + V(*offset)])
    setattr(obj, role + "SpringStiffness", [stiffness])
    obj.recompute()


def summary(made):
    lines = []
    for figure, objs in made.items():
        for obj in objs:
            lines.append("%s: %s%s" % (obj.Label, obj.Status, "" if obj.isValid() else " (INVALID)"))
    return "\n".join(lines)


def render(made, stem):
    import FreeCADGui
    view = FreeCADGui.ActiveDocument.ActiveView
    doc = FreeCAD.ActiveDocument
    for figure, objs in made.items():
        for o in doc.Objects:
            if getattr(o, "ViewObject", None) is not None:
                o.ViewObject.Visibility = o in objs
        view.viewIsometric()
        view.fitAll()
        view.saveImage("%s%s.png" % (stem, figure[3:]), 1200, 400, "White")


def main():
    doc = FreeCAD.newDocument("CrossSectionFigures")
    made = build(doc)
    print(summary(made))
    if os.environ.get("DNURBS_FIGURES_SAVE"):
        doc.saveAs(os.environ["DNURBS_FIGURES_SAVE"])
    if FreeCAD.GuiUp and os.environ.get("DNURBS_FIGURES_PNG"):
        render(made, os.environ["DNURBS_FIGURES_PNG"])
    return made


if __name__ in ("__main__", "cross_section_figures"):  # FreeCAD runs files under their stem
    MADE = main()
