# SPDX-License-Identifier: GPL-3.0-or-later
"""The trimmed ``Part.Face``: a B-spline surface bounded by exact pcurve loops.

Each knot span of each piece of a loop becomes an edge built from its 2D curve
on the surface (``BSplineCurve2d.toShape(surface)``: the pcurve is kept
exactly, OpenCASCADE adds the 3D curve); the outer wire bounds the face and the
hole wires are cut out. One edge per span because OpenCASCADE integrates a
face's area and inertia with one Gauss rule over each pcurve's whole range
(BRepGProp_Face::IntegrationOrder): across the kinks of a rational circle's
parametrization at its knots that rule is off by 1e-4 relative (measured:
full circle as one 3-span pcurve +2.9e-4, as 24 spans -8.8e-5), while one
edge per span gives the area to 1e-15. Measured with FreeCAD 0.20.2: ``Part.Face(surface, wire)`` followed by
``face.cutHoles(holes)`` gives a valid face when the outer loop runs
counter-clockwise in (u, v) and the holes clockwise; a hole oriented the other
way gives an invalid face ("Bad orientation of sub-shape"), so the loops are
oriented before they get here and the result is checked.
"""

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from ._trim_errors import TrimError, loop_name
from ._trim_loops import parameter_range, part_curve


def trimmed_face(surface, loops):
    """The face of ``surface`` inside ``loops``.

    Parameters
    ----------
    surface : Part.BSplineSurface (or any Part surface)
    loops : list of list of dict
        Chained pieces per loop (poles (n, 2) in the surface's parameters),
        outer loop first and counter-clockwise, holes clockwise.

    Returns
    -------
    Part.Face, valid (``isValid()``); TrimError otherwise.
    """
    wires = [loop_wire(surface, pieces, loop_name(i)) for i, pieces in enumerate(loops)]
    face = Part.Face(surface, wires[0])
    if len(wires) > 1:
        face.cutHoles(wires[1:])
    if not face.isValid():
        face.fix(1e-7, 1e-7, 1e-7)
    if not face.isValid():
        raise TrimError("the trimmed face is not valid for OpenCASCADE (check the loops: "
                        "they must not touch each other or the domain corners tangentially)")
    return face


def loop_wire(surface, pieces, name):
    """The closed wire of one loop on ``surface``."""
    edges = []
    for piece in pieces:
        curve = part_curve(piece)
        first, last = parameter_range(piece)
        knots = [t for t in curve.getKnots() if first < t < last]
        for a, b in zip([first] + knots, knots + [last]):
            span = curve.copy()
            span.segment(a, b)
            edges.append(span.toShape(surface, a, b))
    wire = Part.Wire(edges)
    if not wire.isClosed():
        raise TrimError(f"{name}: its edges on the surface do not close into a wire "
                        f"({len(edges)} edges)")
    return wire
