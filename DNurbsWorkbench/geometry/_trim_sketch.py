# SPDX-License-Identifier: GPL-3.0-or-later
"""Trimming loops from FreeCAD shapes: a face's own pcurves, or a sketch (any planar
wires) mapped onto the parameter domain.

Sketch mapping: the sketch's local x, y (its placement undone) become (u, v) by
``u = u0 + su x, v = v0 + sv y``. "parameters" is the identity (draw directly in
parameter units); "unit square" maps the sketch's [0, 1] x [0, 1] onto the whole
domain. The map is affine, so the curves stay exact NURBS (poles mapped,
weights kept).
"""

import numpy as np

import FreeCAD
import Part

from .. import convert
from ._trim_errors import TrimError
from ._trim_flatten import loop_polygon, signed_area
from ._trim_loops import chain, unperiodic

MAPPINGS = ("parameters", "unit square")


def face_loops(face):
    """The trimming loops of ``face`` (outer first) in its NURBS parameter space."""
    try:
        arrays = convert.surface_arrays(face, max_degree=convert.SOLVER_MAX_DEGREE)
    except convert.ConversionError as error:
        raise TrimError(f"the face's own loops: {error}") from None
    return arrays["loops"]


def sketch_loops(sketch, domain=None, mapping="parameters", placement=None, tolerance=1e-7):
    """The closed wires of a sketch as loops in (u, v), the outer (largest) one first.

    Parameters
    ----------
    sketch : document object with a Shape (Sketcher::SketchObject, Part features) or Part.Shape
    domain : ((u0, v0), (u1, v1)), optional
        Needed for ``mapping="unit square"``.
    mapping : "parameters", "unit square", or (u0, v0, su, sv)
    placement : FreeCAD.Placement, optional
        The sketch plane (default: the object's Placement, or the identity for a bare shape).
    tolerance : float
        Largest distance (mm) of an edge from the sketch plane, and of gaps in a wire.

    Returns
    -------
    list of list of dict (pieces per loop)
    """
    shape = getattr(sketch, "Shape", sketch)
    label = getattr(sketch, "Label", "the sketch")
    if not isinstance(shape, Part.Shape) or shape.isNull():
        raise TrimError(f"{label} has no shape to take trimming loops from")
    if placement is None:
        placement = getattr(sketch, "Placement", FreeCAD.Placement())
    to_uv = _mapping(mapping, domain, label)
    wires = shape.Wires
    loose = len(shape.Edges) - sum(len(w.Edges) for w in wires)
    if not wires or loose > 0:
        raise TrimError(f"{label}: every edge must belong to a closed wire "
                        f"({len(wires)} wires, {max(loose, 0)} loose edges)")
    inverse = placement.inverse().toMatrix()
    loops = []
    for index, wire in enumerate(wires):
        name = f"{label}, wire {index + 1}"
        if not wire.isClosed():
            raise TrimError(f"{name} is not closed")
        pieces = [_piece(edge, inverse, to_uv, tolerance, f"{name}, edge {k + 1}")
                  for k, edge in enumerate(wire.OrderedEdges)]
        loops.append(chain(pieces, name, _gap(to_uv, tolerance)))
    areas = [abs(signed_area(loop_polygon(loop, 1e-3 * _size(loop)))) for loop in loops]
    outer = int(np.argmax(areas))
    return [loops[outer]] + [loop for k, loop in enumerate(loops) if k != outer]


def _mapping(mapping, domain, label):
    if isinstance(mapping, str):
        if mapping not in MAPPINGS:
            raise TrimError(f"mapping: expected one of {', '.join(MAPPINGS)} or (u0, v0, su, sv), "
                            f"got {mapping!r}")
        if mapping == "parameters":
            return (0.0, 0.0, 1.0, 1.0)
        if domain is None:
            raise TrimError(f"{label}: the 'unit square' mapping needs the surface's domain")
        (u0, v0), (u1, v1) = domain
        return (float(u0), float(v0), float(u1 - u0), float(v1 - v0))
    try:
        u0, v0, su, sv = (float(x) for x in mapping)
    except (TypeError, ValueError):
        raise TrimError(f"mapping: expected (u0, v0, su, sv), got {mapping!r}") from None
    if su == 0 or sv == 0:
        raise TrimError("mapping: the scales su, sv must not be zero")
    return (u0, v0, su, sv)


def _piece(edge, inverse, to_uv, tolerance, name):
    try:
        arrays = convert.curve_arrays(edge)
    except convert.ConversionError as error:
        raise TrimError(f"{name}: {error}") from None
    local = np.array([list(inverse.multVec(FreeCAD.Vector(*p))) for p in arrays["poles"]])
    if np.abs(local[:, 2]).max() > tolerance:
        raise TrimError(f"{name} does not lie in the sketch plane (it is up to "
                        f"{np.abs(local[:, 2]).max():.3g} mm off it)")
    u0, v0, su, sv = to_uv
    poles = np.column_stack([u0 + su * local[:, 0], v0 + sv * local[:, 1]])
    piece = convert.check_curve_arrays(poles, arrays["weights"], arrays["knots"], arrays["degree"],
                                       arrays["periodic"], dim=2)
    return unperiodic(piece)


def _gap(to_uv, tolerance):
    return tolerance * max(abs(to_uv[2]), abs(to_uv[3]))


def _size(loop):
    poles = np.vstack([piece["poles"] for piece in loop])
    return max(float(np.ptp(poles[:, 0])), float(np.ptp(poles[:, 1])), 1e-300)
