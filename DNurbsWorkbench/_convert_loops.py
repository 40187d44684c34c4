# SPDX-License-Identifier: GPL-3.0-or-later
"""Trimming loops of a face, carried into its NURBS parameter space.

A loop is a list of 2D curve dicts (poles (n, 2)), one per edge in wire
order, each oriented along the loop; the outer loop comes first and runs
counter-clockwise in (u, v), holes run clockwise.

Along a straight direction the NURBS keeps the original parameter, so pcurves
are copied exactly. Along a circular direction the parameter changes by a
non-linear map; a pcurve maps exactly only if it is constant in that
direction or is a straight axis-parallel segment (as on faces of
primitives, fillets, revolved and extruded shapes). Anything else would need
re-approximation and raises InexactConversionError.
"""

import numpy as np

from ._convert_curve2d import curve2d_arrays, reverse_arrays
from ._convert_arrays import curve_dict
from ._convert_errors import ConversionError, InexactConversionError

_TOL = 1e-12     # relative, "constant" coordinate of a pcurve
_SAMPLES = 16    # per edge, for the loop orientation only


def face_loops(face, maps, bounds):
    """Trimming loops of ``face`` in the NURBS parameter space.

    Parameters
    ----------
    face : Part.Face
    maps : (DirectionMap, DirectionMap)
        Original -> NURBS parameter maps along u and v.
    bounds : (u0, u1, v0, v1)
        The face's parameter bounds (original parameters).

    Returns
    -------
    (list of list of dict, bool)
        The loops (outer first) and whether the face is trimmed, i.e. its
        boundary is not just the rectangle ``bounds``.
    """
    outer = face.OuterWire
    wires = [outer] + [w for w in face.Wires if not w.isSame(outer)]
    tols = [_TOL * max(1.0, abs(bounds[0]), abs(bounds[1])),
            _TOL * max(1.0, abs(bounds[2]), abs(bounds[3]))]
    loops, on_rectangle = [], True
    for index, wire in enumerate(wires):
        segments, originals, area = _loop(face, wire, maps, tols)
        if (area < 0.0) == (index == 0):  # outer CCW, holes CW
            segments = [reverse_arrays(s) for s in reversed(segments)]
        loops.append(segments)
        if index == 0:
            on_rectangle = all(_on_rectangle(o["poles"], bounds, tols) for o in originals)
    return loops, len(wires) > 1 or not on_rectangle


def _loop(face, wire, maps, tols):
    segments, originals, samples = [], [], []
    for number, edge in enumerate(wire.OrderedEdges, start=1):
        pcurve = face.curveOnSurface(edge)
        if pcurve is None:
            raise ConversionError(f"edge {number} of a face wire has no curve on the face")
        curve2d, first, last = pcurve[0], float(pcurve[1]), float(pcurve[2])
        original = curve2d_arrays(curve2d, (first, last), periodic_ok=False)
        ends = [_xy(curve2d.value(first)), _xy(curve2d.value(last))]
        mapped = map_pcurve(original, ends, maps, tols, f"edge {number} ({type(curve2d).__name__})")
        params = np.linspace(first, last, _SAMPLES)
        if edge.Orientation == "Reversed":
            mapped, params = reverse_arrays(mapped), params[::-1]
        segments.append(mapped)
        originals.append(original)
        samples += [_xy(curve2d.value(t)) for t in params]
    return segments, originals, _signed_area(np.array(samples))


def map_pcurve(arrays, ends, maps, tols, what):
    """Carry a 2D curve dict through the per-direction parameter maps.

    Parameters
    ----------
    arrays : dict
        Non-periodic 2D curve dict in original (u, v), poles (n, 2).
    ends : (2, 2) array_like
        Its start and end points (u, v).
    maps : (DirectionMap, DirectionMap)
    tols : (float, float)
        Tolerance for "constant" along u and v.
    what : str
        Name of the curve for error messages.

    Returns
    -------
    dict
        The curve in NURBS (u, v), poles (n, 2).
    """
    if all(m.identity for m in maps):
        return arrays
    poles = arrays["poles"]
    varies = [np.ptp(poles[:, k]) > tols[k] for k in (0, 1)]
    moving = [k for k in (0, 1) if varies[k] and not maps[k].identity]
    if not moving or (arrays["degree"] == 1 and _axis_parallel(poles, maps, tols)):
        return dict(arrays, poles=_map_poles(poles, maps))
    if sum(varies) == 1 and _monotone(poles[:, moving[0]]):
        return _segment(ends, arrays, maps)
    raise InexactConversionError(
        f"the trimming curve of {what} is not an iso-parametric line along the "
        "circular direction of the surface, so it has no exact image in the NURBS "
        "parameter space; use surface_arrays(face, loops=False) for the surface alone")


def _axis_parallel(poles, maps, tols):
    """Every polyline leg that moves along a mapped direction is parallel to it."""
    steps = np.abs(np.diff(poles, axis=0)) > np.array(tols)
    for k in (0, 1):
        if not maps[k].identity and np.any(steps[:, k] & steps[:, 1 - k]):
            return False
    return True


def _monotone(values):
    steps = np.diff(values)
    return bool(np.all(steps >= 0.0) or np.all(steps <= 0.0))


def _map_poles(poles, maps):
    mapped = poles.copy()
    for k in (0, 1):
        if not maps[k].identity:
            mapped[:, k] = [maps[k](t) for t in poles[:, k]]
    return mapped


def _segment(ends, arrays, maps):
    """Straight segment between the mapped end points, same parameter range."""
    p = arrays["degree"]
    first, last = arrays["knots"][p], arrays["knots"][len(arrays["knots"]) - p - 1]
    poles = _map_poles(np.array(ends, dtype=np.float64), maps)
    return curve_dict(poles, np.ones(2), [first, first, last, last], 1, dim=2)


def _on_rectangle(poles, bounds, tols):
    u0, u1, v0, v1 = bounds
    for k, (lo, hi) in ((0, (u0, u1)), (1, (v0, v1))):
        for side in (lo, hi):
            if np.all(np.abs(poles[:, k] - side) <= tols[k] * 1e3):
                return True
    return False


def _signed_area(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _xy(point):
    return (point.x, point.y)

