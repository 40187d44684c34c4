# SPDX-License-Identifier: GPL-3.0-or-later
"""Trimming loops as exact 2D NURBS pieces in a surface's parameter plane (§7.2).

A loop is given as one closed curve or a list of curves that chain end to
start: ``Part.Geom2d`` curves (lines, segments, circles and arcs, ellipses,
Bezier and B-spline curves), D-NURBS curves (``dn.solver.Curve`` with z = 0,
e.g. the trimming curves of the paper's Fig. 1), 2D curve dicts as
``convert.curve2d_arrays`` returns them, or a polygon ``(k, 2)`` of (u, v)
vertices. Each curve becomes a piece: a non-periodic curve dict with poles
(n, 2), oriented along the loop; consecutive pieces meet exactly (their end
poles are snapped together within the gap tolerance).
"""

import numpy as np

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from .. import convert
from .._convert_curve2d import reverse_arrays
from ._trim_errors import TrimError, loop_name

_CURVE_BASE = type(Part.Line()).__mro__[1]  # Part.Curve, the base of 3D curves (not exported)


def loop_pieces(loops, gap):
    """Every loop as a list of chained pieces.

    Parameters
    ----------
    loops : list
        Outer loop first, then holes; each one closed curve, a list of
        curves, or a polygon (k, 2).
    gap : float
        Largest distance (parameter units) between the end of one curve and
        the start of the next (and between a loop's end and its start).

    Returns
    -------
    list of list of dict
        Pieces per loop (poles (n, 2), weights (n,), knots, degree, periodic=False).
    """
    if not isinstance(loops, (list, tuple)) or not loops:
        raise TrimError("loops: expected a non-empty list of closed loops, the outer loop first "
                        f"(got {type(loops).__name__})")
    return [chain(curves_of(item, loop_name(i)), loop_name(i), gap) for i, item in enumerate(loops)]


def curves_of(item, name):
    """The pieces (unchained) of one loop as given."""
    polygon = _as_polygon(item)
    if polygon is not None:
        if len(polygon) < 3:
            raise TrimError(f"{name}: a polygon needs at least 3 vertices (got {len(polygon)})")
        return [polyline(polygon, name)]
    items = list(item) if isinstance(item, (list, tuple)) else [item]
    if not items:
        raise TrimError(f"{name} is empty")
    return [piece_of(curve, f"{name}, curve {k + 1}" if len(items) > 1 else name)
            for k, curve in enumerate(items)]


def piece_of(curve, name):
    """One curve as a non-periodic 2D curve dict."""
    from .. import solver

    try:
        if isinstance(curve, dict):
            arrays = convert.check_curve_arrays(curve["poles"], curve["weights"], curve["knots"],
                                                curve["degree"], curve.get("periodic", False), dim=2)
        elif isinstance(curve, Part.Geom2d.Curve2d):
            arrays = convert.curve2d_arrays(curve, periodic_ok=False)
        elif isinstance(curve, solver.Curve):
            arrays = _planar(curve, name)
        elif isinstance(curve, (Part.Shape, _CURVE_BASE)):
            raise TrimError(f"{name}: {type(curve).__name__} is a 3D curve or shape; loops live in "
                            "the parameter plane (Part.Geom2d curves), or map a sketch onto it with "
                            "sketch_loops()")
        else:
            raise TrimError(f"{name}: cannot use {type(curve).__name__} as a trimming curve "
                            "(expected Part.Geom2d curves, dn.solver.Curve, curve dicts or a "
                            "(k, 2) polygon)")
    except (KeyError, convert.ConversionError) as error:
        raise TrimError(f"{name}: {error}") from None
    return unperiodic(arrays)


def _as_polygon(item):
    if isinstance(item, dict):
        return None
    try:
        array = np.asarray(item, dtype=float)
    except (TypeError, ValueError):
        return None
    return array if array.ndim == 2 and array.shape[1] == 2 else None


def polyline(vertices, name):
    """The closed polygon through ``vertices`` as one degree-1 curve."""
    if not np.all(np.isfinite(vertices)):
        raise TrimError(f"{name}: the polygon has NaN or infinite vertices")
    if np.array_equal(vertices[0], vertices[-1]):
        vertices = vertices[:-1]
    poles = np.vstack([vertices, vertices[:1]])
    n = len(poles)
    knots = np.concatenate([[0.0], np.arange(n, dtype=float), [n - 1.0]])
    return convert.check_curve_arrays(poles, np.ones(n), knots, 1, False, dim=2)


def _planar(curve, name):
    poles = curve.poles
    size = max(1.0, float(np.abs(poles).max()))
    if np.abs(poles[:, 2]).max() > 1e-12 * size:
        raise TrimError(f"{name}: a D-NURBS trimming curve must lie in the plane z = 0 "
                        f"(its poles reach z = {np.abs(poles[:, 2]).max():.3g})")
    return convert.check_curve_arrays(poles[:, :2], curve.weights, curve.knots, curve.degree,
                                      curve.periodic, dim=2)


def unperiodic(arrays):
    """The same curve in clamped, non-periodic form (OpenCASCADE inserts the knots)."""
    if not arrays["periodic"]:
        return arrays
    curve = part_curve(arrays)
    curve.setNotPeriodic()
    return convert.curve2d_arrays(curve)


def part_curve(piece):
    """The ``Part.Geom2d.BSplineCurve2d`` of a piece."""
    return convert.make_bspline_curve2d(piece["poles"], piece["weights"], piece["knots"],
                                        piece["degree"], piece["periodic"])


def parameter_range(piece):
    knots, p = piece["knots"], piece["degree"]
    return float(knots[p]), float(knots[len(knots) - p - 1])


def end_points(piece):
    """(start, end) points (2,) of a piece."""
    curve = part_curve(piece)
    first, last = parameter_range(piece)
    return tuple(np.array([q.x, q.y]) for q in (curve.value(first), curve.value(last)))


def chain(pieces, name, gap):
    """Orient each piece along the loop and close the joints; TrimError on gaps."""
    pieces = list(pieces)
    ends = [end_points(piece) for piece in pieces]
    if len(pieces) > 1 and _nearest(ends[0][0], ends[1]) < _nearest(ends[0][1], ends[1]):
        pieces[0], ends[0] = reverse_arrays(pieces[0]), ends[0][::-1]
    for k in range(1, len(pieces)):
        previous_end = ends[k - 1][1]
        if np.linalg.norm(ends[k][1] - previous_end) < np.linalg.norm(ends[k][0] - previous_end):
            pieces[k], ends[k] = reverse_arrays(pieces[k]), ends[k][::-1]
        distance = np.linalg.norm(ends[k][0] - previous_end)
        if distance > gap:
            raise TrimError(f"{name}: curve {k + 1} does not start where curve {k} ends "
                            f"(gap {distance:.3g} at {_at(previous_end)})")
    distance = np.linalg.norm(ends[-1][1] - ends[0][0])
    if distance > gap:
        raise TrimError(f"{name} is not closed: it ends at {_at(ends[-1][1])}, {distance:.3g} "
                        f"from its start {_at(ends[0][0])}")
    return [_snapped(piece, _end_of(pieces[k - 1], ends[k - 1][1])) for k, piece in enumerate(pieces)]


def _nearest(point, candidates):
    return min(np.linalg.norm(point - c) for c in candidates)


def _end_of(piece, evaluated):
    """The end point of a piece: its last pole when the end is clamped."""
    knots, p = piece["knots"], piece["degree"]
    return piece["poles"][-1] if knots[-1] == knots[len(knots) - p - 1] else evaluated


def _snapped(piece, start):
    """The piece with its first pole moved onto ``start`` (clamped ends only), so
    that consecutive pieces share their joint exactly."""
    knots, p = piece["knots"], piece["degree"]
    if knots[0] != knots[p]:
        return piece
    poles = piece["poles"].copy()
    poles[0] = start
    return dict(piece, poles=poles)


def reversed_loop(pieces):
    """The loop traversed the other way."""
    return [reverse_arrays(piece) for piece in reversed(pieces)]


def _at(point):
    return f"({point[0]:.9g}, {point[1]:.9g})"
