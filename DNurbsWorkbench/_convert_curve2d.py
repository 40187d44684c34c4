# SPDX-License-Identifier: GPL-3.0-or-later
"""Curves of a surface's parameter plane (Part.Geom2d) -> exact NURBS arrays.

FreeCAD 0.20's ``Geom2d`` ``toBSpline()`` approximates conics (degree 8,
polynomial), so conics are built here with the exact rational quadratic
layout of _convert_conic. Each conic's frame is read off the curve itself by
evaluation (E(t) = C + cos t X + sin t Y holds for any handedness), so
clockwise circles and indirect frames need no special case.
"""

import math

import numpy as np

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from ._convert_arrays import curve_dict
from ._convert_bspline import bspline_curve_dict, build_curve, restrict_curve
from ._convert_conic import ellipse_arc, hyperbola_arc, parabola_arc
from ._convert_curve import bezier_dict, check_range
from ._convert_errors import ConversionError, UnsupportedGeometryError
from ._convert_validate import MAX_DEGREE

G2 = Part.Geom2d
_ARC_BASIS = {G2.ArcOfCircle2d: "Circle", G2.ArcOfEllipse2d: "Ellipse",
              G2.ArcOfParabola2d: "Parabola", G2.ArcOfHyperbola2d: "Hyperbola"}


def curve2d_arrays(geom2d, param_range=None, max_degree=MAX_DEGREE, periodic_ok=True):
    """Exact NURBS arrays of a 2D curve (e.g. a trimming curve in (u, v)).

    Parameters
    ----------
    geom2d : Part.Geom2d.Curve2d
        Line2d (needs ``param_range``), Line2dSegment, Circle2d, Ellipse2d,
        Parabola2d, Hyperbola2d, their arcs, BezierCurve2d, BSplineCurve2d.
    param_range : (float, float), optional
        Range to convert instead of the curve's own.
    max_degree : int
    periodic_ok : bool
        If False, a closed periodic curve is returned in clamped
        (non-periodic) form, the same curve (used for trimming loops).

    Returns
    -------
    dict
        ``poles`` (n, 2), ``weights`` (n,), ``knots``, ``degree``, ``periodic``.
    """
    if not isinstance(geom2d, G2.Curve2d):
        raise UnsupportedGeometryError(
            f"cannot convert {type(geom2d).__name__} as a 2D curve (expected Part.Geom2d)")
    bounds = param_range if param_range is not None else (
        geom2d.FirstParameter, geom2d.LastParameter)
    first, last = float(bounds[0]), float(bounds[1])
    check_range(first, last, type(geom2d).__name__)
    return _convert(geom2d, first, last, max_degree, periodic_ok)


def _convert(geom, first, last, max_degree, periodic_ok):
    if isinstance(geom, (G2.BSplineCurve2d, G2.BezierCurve2d)):
        return _spline(geom, first, last, max_degree, periodic_ok)
    if isinstance(geom, (G2.Line2d, G2.Line2dSegment)):
        poles = np.array([_xy(geom.value(first)), _xy(geom.value(last))])
        return curve_dict(poles, np.ones(2), [first, first, last, last], 1, dim=2)
    basis = getattr(geom, _ARC_BASIS[type(geom)]) if type(geom) in _ARC_BASIS else geom
    if isinstance(basis, (G2.Circle2d, G2.Ellipse2d)):
        full = not (type(geom) in _ARC_BASIS) and _is_full_turn(first, last)
        return _checked(ellipse_arc(*_ellipse_frame(basis), first, last,
                                    periodic=full and periodic_ok))
    if isinstance(basis, G2.Parabola2d):
        return _checked(parabola_arc(*_parabola_frame(basis), first, last))
    if isinstance(basis, G2.Hyperbola2d):
        return _checked(hyperbola_arc(*_hyperbola_frame(basis), first, last))
    raise UnsupportedGeometryError(
        f"Part.Geom2d.{type(geom).__name__} has no exact NURBS form here; supported: "
        "lines, circles, ellipses, parabolas, hyperbolas, Bezier and B-spline curves")


def _spline(geom, first, last, max_degree, periodic_ok):
    curve = geom if isinstance(geom, G2.BSplineCurve2d) else build_curve(bezier_dict(geom))
    curve = restrict_curve(curve, first, last)  # a part of a period comes back clamped
    if curve.isPeriodic() and not periodic_ok:
        curve = curve.copy()
        curve.setNotPeriodic()
    return bspline_curve_dict(curve, max_degree)


def _checked(arrays):
    return curve_dict(dim=2, **arrays)


def _is_full_turn(first, last):
    return abs((last - first) - 2.0 * math.pi) <= 1e-12 * max(1.0, abs(first), abs(last))


def _xy(point):
    return (point.x, point.y)


def _ellipse_frame(conic):
    """(centre, X, Y) with conic.value(t) = centre + cos t X + sin t Y."""
    p0, p90, p180 = (np.array(_xy(conic.value(t))) for t in (0.0, 0.5 * math.pi, math.pi))
    center = 0.5 * (p0 + p180)
    return center, p0 - center, p90 - center


def _parabola_frame(conic):
    """(origin, A, B) with conic.value(t) = origin + t^2 A + t B."""
    pm, p0, pp = (np.array(_xy(conic.value(t))) for t in (-1.0, 0.0, 1.0))
    return p0, 0.5 * (pp + pm) - p0, 0.5 * (pp - pm)


def _hyperbola_frame(conic):
    """(centre, A, B) with conic.value(t) = centre + cosh t A + sinh t B."""
    pm, p0, pp = (np.array(_xy(conic.value(t))) for t in (-1.0, 0.0, 1.0))
    axis_a = (0.5 * (pp + pm) - p0) / (math.cosh(1.0) - 1.0)
    return p0 - axis_a, axis_a, 0.5 * (pp - pm) / math.sinh(1.0)


def reverse_arrays(arrays):
    """The same non-periodic curve traversed backwards: t -> first + last - t.

    Parameters
    ----------
    arrays : dict
        Non-periodic curve dict, poles (n, dim).

    Returns
    -------
    dict
    """
    if arrays["periodic"]:
        raise ConversionError("internal: reverse_arrays needs a non-periodic curve")
    knots = arrays["knots"]
    p = arrays["degree"]
    first, last = knots[p], knots[len(knots) - p - 1]
    return dict(arrays, poles=arrays["poles"][::-1].copy(),
                weights=arrays["weights"][::-1].copy(),
                knots=(first + last) - knots[::-1])
