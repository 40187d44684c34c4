# SPDX-License-Identifier: GPL-3.0-or-later
"""Exact copies between Part B-spline geometry and NURBS array dicts.

Nothing here re-approximates: poles and weights are copied, knots are only
flattened or grouped (see _convert_knots). Restricting to a sub-range uses
OpenCASCADE's ``segment`` (knot insertion), which is exact up to rounding.
"""

import numpy as np

import FreeCAD
import Part

from ._convert_arrays import curve_dict, surface_dict
from ._convert_errors import ConversionError
from ._convert_knots import flat_to_occt, occt_to_flat
from ._convert_validate import MAX_DEGREE

_REL_TOL = 1e-14  # range ends closer than this (relative) count as equal


def bspline_curve_dict(curve, max_degree=MAX_DEGREE):
    """Copy a ``Part.BSplineCurve`` or ``Part.Geom2d.BSplineCurve2d``.

    Returns
    -------
    dict
        Curve dict (see _convert_arrays); poles (n, 3) or (n, 2).
    """
    dim = 2 if isinstance(curve, Part.Geom2d.Curve2d) else 3
    periodic = bool(curve.isPeriodic())
    poles = np.array([_coords(p, dim) for p in curve.getPoles()], dtype=np.float64)
    knots = occt_to_flat(curve.getKnots(), curve.getMultiplicities(), periodic)
    return curve_dict(poles, curve.getWeights(), knots, curve.Degree, periodic,
                      dim=dim, max_degree=max_degree)


def bspline_surface_dict(surface, max_degree=MAX_DEGREE):
    """Copy a ``Part.BSplineSurface``.

    Returns
    -------
    dict
        Surface dict; poles (nu, nv, 3), weights (nu, nv).
    """
    periodic_u, periodic_v = bool(surface.isUPeriodic()), bool(surface.isVPeriodic())
    poles = np.array([[_coords(p, 3) for p in row] for row in surface.getPoles()],
                     dtype=np.float64)
    knots_u = occt_to_flat(surface.getUKnots(), surface.getUMultiplicities(), periodic_u)
    knots_v = occt_to_flat(surface.getVKnots(), surface.getVMultiplicities(), periodic_v)
    return surface_dict(poles, surface.getWeights(), knots_u, knots_v,
                        surface.UDegree, surface.VDegree, periodic_u, periodic_v,
                        max_degree=max_degree)


def build_curve(arrays):
    """Build ``Part.BSplineCurve`` (poles (n, 3)) or ``BSplineCurve2d``
    (poles (n, 2)) from a validated curve dict."""
    dim = arrays["poles"].shape[1]
    knots, mults = flat_to_occt(arrays["knots"], arrays["periodic"])
    if dim == 3:
        curve, vector = Part.BSplineCurve(), FreeCAD.Vector
    else:
        curve, vector = Part.Geom2d.BSplineCurve2d(), FreeCAD.Base.Vector2d
    poles = [vector(*map(float, p)) for p in arrays["poles"]]
    _occt_call(curve.buildFromPolesMultsKnots, poles, mults, knots,
               arrays["periodic"], arrays["degree"], [float(w) for w in arrays["weights"]])
    return curve


def build_surface(arrays):
    """Build ``Part.BSplineSurface`` from a validated surface dict."""
    knots_u, mults_u = flat_to_occt(arrays["knots_u"], arrays["periodic_u"])
    knots_v, mults_v = flat_to_occt(arrays["knots_v"], arrays["periodic_v"])
    poles = [[FreeCAD.Vector(*map(float, p)) for p in row] for row in arrays["poles"]]
    weights = [[float(w) for w in row] for row in arrays["weights"]]
    surface = Part.BSplineSurface()
    _occt_call(surface.buildFromPolesMultsKnots, poles, mults_u, mults_v, knots_u,
               knots_v, arrays["periodic_u"], arrays["periodic_v"],
               arrays["degree_u"], arrays["degree_v"], weights)
    return surface


def _occt_call(build, *args):
    try:
        build(*args)
    except Exception as exc:  # Part.OCCError and friends: not a ValueError
        raise ConversionError(f"OpenCASCADE rejected the B-spline: {exc}") from None


def _coords(point, dim):
    return (point.x, point.y, point.z) if dim == 3 else (point.x, point.y)


def restrict_curve(curve, first, last):
    """Return ``curve`` limited to [first, last] (a copy only if it changes).

    A periodic curve asked for a full period (or more) stays periodic.
    Parameters outside a non-periodic curve's domain raise ConversionError.
    """
    lo, hi = curve.FirstParameter, curve.LastParameter
    if not first < last:
        raise ConversionError(f"empty parameter range [{first!r}, {last!r}]")
    tol = _REL_TOL * max(1.0, abs(lo), abs(hi))
    if curve.isPeriodic():
        if last - first >= (hi - lo) - tol:
            return curve
    else:
        if first < lo - tol or last > hi + tol:
            raise ConversionError(
                f"parameter range [{first!r}, {last!r}] leaves the curve's domain "
                f"[{lo!r}, {hi!r}]")
        if first <= lo + tol and last >= hi - tol:
            return curve
        first, last = max(first, lo), min(last, hi)
    part = curve.copy()
    part.segment(first, last)
    return part


def restrict_surface(arrays, bounds):
    """Limit a surface dict to bounds = (u0, u1, v0, v1).

    Each direction is cut row by row as a rational curve (OpenCASCADE knot
    insertion in homogeneous coordinates), so a direction that is not cut
    keeps its knots, poles and periodicity untouched.

    Returns
    -------
    dict
        The same dict if nothing is cut, otherwise a new surface dict.
    """
    u0, u1, v0, v1 = bounds
    if _needs_cut(arrays, "u", u0, u1):
        arrays = _cut_direction(arrays, "u", u0, u1)
    if _needs_cut(arrays, "v", v0, v1):
        arrays = _cut_direction(arrays, "v", v0, v1)
    return arrays


def domain(knots, degree, periodic):
    """Parameter domain (first, last) of a solver knot vector."""
    if periodic:
        return float(knots[0]), float(knots[-1])
    return float(knots[degree]), float(knots[len(knots) - degree - 1])


def _needs_cut(arrays, name, first, last):
    periodic = arrays["periodic_" + name]
    lo, hi = domain(arrays["knots_" + name], arrays["degree_" + name], periodic)
    if not first < last:
        raise ConversionError(f"empty {name} range [{first!r}, {last!r}]")
    tol = _REL_TOL * max(1.0, abs(lo), abs(hi))
    if periodic:
        return last - first < (hi - lo) - tol
    if first < lo - tol or last > hi + tol:
        raise ConversionError(
            f"{name} range [{first!r}, {last!r}] leaves the surface's domain "
            f"[{lo!r}, {hi!r}]")
    return first > lo + tol or last < hi - tol


def _cut_direction(arrays, name, first, last):
    """Segment every pole row along direction ``name`` to [first, last]."""
    along_u = name == "u"
    poles = arrays["poles"] if not along_u else arrays["poles"].transpose(1, 0, 2)
    weights = arrays["weights"] if not along_u else arrays["weights"].T
    rows = [_cut_row(p, w, arrays, name, first, last) for p, w in zip(poles, weights)]
    knots = rows[0]["knots"]
    if any(not np.array_equal(r["knots"], knots) for r in rows):
        raise RuntimeError("internal: rows of one surface segmented to different knots")
    new_poles = np.array([r["poles"] for r in rows])
    new_weights = np.array([r["weights"] for r in rows])
    if along_u:
        new_poles, new_weights = new_poles.transpose(1, 0, 2), new_weights.T
    result = dict(arrays, poles=new_poles, weights=new_weights)
    result["knots_" + name] = knots
    result["periodic_" + name] = rows[0]["periodic"]
    return surface_dict(**result)


def _cut_row(poles, weights, arrays, name, first, last):
    row = curve_dict(poles, weights, arrays["knots_" + name], arrays["degree_" + name],
                     arrays["periodic_" + name])
    cut = bspline_curve_dict(restrict_curve(build_curve(row), first, last))
    if np.all(weights == weights[0]):
        # OpenCASCADE stores a constant weight vector as 1.0; the surface needs
        # the row's own constant back (knot insertion keeps it constant).
        cut["weights"] = np.full_like(cut["weights"], weights[0])
    return cut
