# SPDX-License-Identifier: GPL-3.0-or-later
"""Space curves (Part geometry or edges) -> exact NURBS arrays.

B-spline and Bezier curves are copied. Lines and conics go through
OpenCASCADE's ``BRepBuilderAPI_NurbsConvert`` (``edge.toNurbs()``), which is
exact for them (rational quadratic, Convert_TgtThetaOver2) and keeps the
edge's parameter range as the knot range. FreeCAD's ``Curve.toNurbs()`` is
not used: it reparametrises the knots to start at 0 and, for hyperbolas,
returns a degree-8 polynomial approximation.
"""

import math

import numpy as np

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from ._convert_arrays import curve_dict
from ._convert_bspline import bspline_curve_dict, build_curve, restrict_curve
from ._convert_errors import ConversionError, UnsupportedGeometryError
from ._convert_knots import relabel_turns
from ._convert_validate import MAX_DEGREE

# Curve types whose NurbsConvert result is exact (checked in tests/convert).
_EXACT_VIA_OCCT = (Part.Line, Part.LineSegment, Part.Circle, Part.ArcOfCircle,
                   Part.Ellipse, Part.ArcOfEllipse, Part.Parabola, Part.ArcOfParabola,
                   Part.Hyperbola, Part.ArcOfHyperbola)
_INFINITE = 1e99  # FreeCAD reports unbounded parameters as +-2e100
# The common base of Part's 3D curves is not exported by the Part module.
CURVE_BASE = next(c for c in Part.Line.__mro__ if c.__name__ == "Curve")


def curve_arrays(geom_or_edge, param_range=None, max_degree=MAX_DEGREE):
    """Exact NURBS arrays of a space curve.

    Parameters
    ----------
    geom_or_edge : Part.Edge or Part.Curve
        An edge (its curve over ``edge.ParameterRange``; the edge's
        orientation is not applied) or a curve geometry (over its own range).
    param_range : (float, float), optional
        Parameter range to use instead; required for an infinite ``Part.Line``.
    max_degree : int
        Largest accepted degree (25 = OpenCASCADE, 5 = solver).

    Returns
    -------
    dict
        ``poles`` (n, 3) float64, ``weights`` (n,), ``knots`` (solver
        convention: n + degree + 1 values, or n + 1 if periodic), ``degree``,
        ``periodic``.
    """
    curve, (first, last) = curve_and_range(geom_or_edge, param_range)
    if isinstance(curve, _EXACT_VIA_OCCT):
        own_edge = isinstance(geom_or_edge, Part.Edge) and param_range is None
        edge = geom_or_edge if own_edge else Part.Edge(curve, first, last)
        arrays = _nurbs_convert(edge, curve, first, last)
    else:
        arrays = bspline_curve_dict(_as_bspline(curve, first, last))
    return curve_dict(dim=3, max_degree=max_degree, **arrays)


def _nurbs_convert(edge, curve, first, last):
    """Arrays of BRepBuilderAPI_NurbsConvert's exact form of a line or conic
    edge, labelled by [first, last] (MakeEdge may have folded the range)."""
    arrays = bspline_curve_dict(edge.toNurbs().Edge1.Curve)
    period = curve.period() if curve.isPeriodic() else math.inf
    arrays["knots"] = relabel_turns(arrays["knots"], arrays["degree"], arrays["periodic"],
                                    first, last, period)
    return arrays


def curve_and_range(obj, param_range):
    """Underlying curve geometry and the finite parameter range to convert."""
    if isinstance(obj, Part.Edge):
        if obj.Degenerated:
            raise ConversionError("a degenerated edge (a point) has no curve to convert")
        curve = obj.Curve
        bounds = obj.ParameterRange
    elif isinstance(obj, Part.Shape):
        raise ConversionError(f"expected a Part.Edge or a Part curve, got a {obj.ShapeType}")
    elif isinstance(obj, CURVE_BASE):
        curve = obj
        bounds = (obj.FirstParameter, obj.LastParameter)
    else:
        raise UnsupportedGeometryError(
            f"cannot convert {type(obj).__name__} to a NURBS curve "
            "(expected a Part.Edge or a Part curve)")
    first, last = (float(x) for x in (param_range if param_range is not None else bounds))
    check_range(first, last, type(curve).__name__)
    return curve, (first, last)


def check_range(first, last, what):
    """Raise unless [first, last] is a finite, non-empty parameter range."""
    if not (math.isfinite(first) and math.isfinite(last)) or max(abs(first), abs(last)) >= _INFINITE:
        raise ConversionError(
            f"{what} is unbounded: pass an edge or param_range=(first, last)")
    if not first < last:
        raise ConversionError(f"empty parameter range [{first!r}, {last!r}] on {what}")


def _as_bspline(curve, first, last):
    if isinstance(curve, Part.BSplineCurve):
        return restrict_curve(curve, first, last)
    if isinstance(curve, Part.BezierCurve):
        return restrict_curve(build_curve(bezier_dict(curve)), first, last)
    raise UnsupportedGeometryError(
        f"Part.{type(curve).__name__} has no exact NURBS form here (OpenCASCADE "
        "would approximate it); supported: lines, circles, ellipses, parabolas, "
        "hyperbolas, Bezier and B-spline curves")


def bezier_dict(curve):
    """Curve dict of a Bezier curve (``Part.BezierCurve`` or ``BezierCurve2d``):
    one span, clamped knots [0]*(p+1) + [1]*(p+1), poles (p+1, dim)."""
    dim = 2 if isinstance(curve, Part.Geom2d.Curve2d) else 3
    poles = np.array([(p.x, p.y, p.z) if dim == 3 else (p.x, p.y) for p in curve.getPoles()],
                     dtype=np.float64)
    degree = curve.Degree
    knots = [0.0] * (degree + 1) + [1.0] * (degree + 1)
    return curve_dict(poles, curve.getWeights(), knots, degree, False, dim=dim)
