# SPDX-License-Identifier: GPL-3.0-or-later
"""Surfaces (Part geometry or faces) -> exact NURBS arrays.

B-spline and Bezier surfaces are copied (and cut to the requested bounds).
Elementary surfaces and surfaces of revolution / extrusion are converted by
OpenCASCADE's ``BRepBuilderAPI_NurbsConvert`` on a rectangular face over the
bounds, which is exact for them. That conversion keeps the parameter along
straight directions and replaces an angle by the rational tan(theta/2)
parameter along circular ones (knots stay at the span-end angles); each
direction's map is recorded (:class:`DirectionMap`) so trimming curves can be
carried over, and checked numerically against the original surface, so an
inexact conversion can never pass silently.
"""

import math

import numpy as np

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from ._convert_arrays import surface_dict
from ._convert_bspline import (bspline_surface_dict, build_surface, domain,
                               restrict_surface)
from ._convert_conic import circular_parameter, hyperbolic_parameter
from ._convert_curve import check_range
from ._convert_errors import InexactConversionError, UnsupportedGeometryError
from ._convert_knots import relabel_turns
from ._convert_validate import MAX_DEGREE, model_size

_CHECK_TOL = 1e-9  # relative; exact conversions agree to ~1e-15
# The common base of Part's surfaces is not exported by the Part module.
SURFACE_BASE = next(c for c in Part.Plane.__mro__ if c.__name__ == "GeometrySurface")


class DirectionMap:
    """Map from the original surface parameter to the NURBS parameter along
    one direction: ``kind`` is "identity", "circular" or "hyperbolic"."""

    def __init__(self, kind, knots=None, periodic=False):
        self.kind = kind
        self.breaks = np.unique(knots) if knots is not None else None
        self.periodic = periodic

    @property
    def identity(self):
        return self.kind == "identity"

    def __call__(self, t):
        if self.identity:
            return float(t)
        shift = 0.0
        if self.periodic:
            first, period = self.breaks[0], self.breaks[-1] - self.breaks[0]
            shift = period * math.floor((t - first) / period)
            t = t - shift
        to_nurbs = circular_parameter if self.kind == "circular" else hyperbolic_parameter
        return to_nurbs(t, self.breaks) + shift


IDENTITY = DirectionMap("identity")


def surface_over(surface, bounds):
    """Exact NURBS of ``surface`` over bounds = (u0, u1, v0, v1).

    Returns
    -------
    (dict, (DirectionMap, DirectionMap))
        Surface dict (poles (nu, nv, 3), ...) and the u and v parameter maps.
    """
    u0, u1, v0, v1 = (float(b) for b in bounds)
    check_range(u0, u1, f"Part.{type(surface).__name__} (u)")
    check_range(v0, v1, f"Part.{type(surface).__name__} (v)")
    bounds = (u0, u1, v0, v1)
    if isinstance(surface, Part.RectangularTrimmedSurface):
        return surface_over(surface.BasisSurface, bounds)
    if isinstance(surface, Part.BSplineSurface):
        return restrict_surface(bspline_surface_dict(surface), bounds), (IDENTITY, IDENTITY)
    if isinstance(surface, Part.BezierSurface):
        return restrict_surface(bezier_surface_dict(surface), bounds), (IDENTITY, IDENTITY)
    kinds = direction_kinds(surface)
    nurbs = surface.toShape(*bounds).toNurbs().Faces[0].Surface
    arrays = bspline_surface_dict(nurbs)
    periods = (surface.UPeriod() if surface.isUPeriodic() else None,
               surface.VPeriod() if surface.isVPeriodic() else None)
    for period, name, lo, hi in zip(periods, "uv", (u0, v0), (u1, v1)):
        if period is not None:  # MakeFace folds periodic ranges: undo it
            arrays["knots_" + name] = relabel_turns(
                arrays["knots_" + name], arrays["degree_" + name], arrays["periodic_" + name],
                lo, hi, period)
    arrays = restrict_surface(arrays, bounds)
    maps = tuple(_direction_map(kind, arrays, name, lo, hi)
                 for kind, name, lo, hi in zip(kinds, "uv", (u0, v0), (u1, v1)))
    check_maps(surface, arrays, maps, bounds)
    return arrays, maps


def direction_kinds(surface):
    """("identity" | "circular" | "hyperbolic") for u and v of an analytic surface."""
    if isinstance(surface, Part.Plane):
        return "identity", "identity"
    if isinstance(surface, (Part.Cylinder, Part.Cone)):
        return "circular", "identity"
    if isinstance(surface, (Part.Sphere, Part.Toroid)):
        return "circular", "circular"
    if isinstance(surface, Part.SurfaceOfRevolution):
        return "circular", _curve_kind(surface.BasisCurve, surface)
    if isinstance(surface, Part.SurfaceOfExtrusion):
        return _curve_kind(surface.BasisCurve, surface), "identity"
    raise UnsupportedGeometryError(
        f"Part.{type(surface).__name__} has no exact NURBS form here (OpenCASCADE would "
        "approximate it); supported: planes, cylinders, cones, spheres, tori, surfaces "
        "of revolution and extrusion, Bezier and B-spline surfaces")


def _curve_kind(curve, surface):
    if isinstance(curve, (Part.Line, Part.LineSegment, Part.BSplineCurve, Part.BezierCurve,
                          Part.Parabola, Part.ArcOfParabola)):
        return "identity"
    if isinstance(curve, (Part.Circle, Part.ArcOfCircle, Part.Ellipse, Part.ArcOfEllipse)):
        return "circular"
    if isinstance(curve, (Part.Hyperbola, Part.ArcOfHyperbola)):
        return "hyperbolic"
    raise UnsupportedGeometryError(
        f"Part.{type(surface).__name__} of a Part.{type(curve).__name__} has no exact "
        "NURBS form here")


def _direction_map(kind, arrays, name, lo, hi):
    if kind == "identity":
        return IDENTITY
    knots, periodic = arrays["knots_" + name], arrays["periodic_" + name]
    first, last = domain(knots, arrays["degree_" + name], periodic)
    tol = 1e-12 * max(1.0, abs(lo), abs(hi))
    if abs(first - lo) > tol or abs(last - hi) > tol:
        raise RuntimeError(
            f"internal: NurbsConvert moved the {name} range [{lo}, {hi}] to [{first}, {last}]")
    return DirectionMap(kind, knots, periodic)


def check_maps(surface, arrays, maps, bounds, samples=5):
    """Raise InexactConversionError unless NURBS(map(u), map(v)) == surface(u, v)
    at a grid of interior parameters."""
    nurbs = build_surface(arrays)
    u0, u1, v0, v1 = bounds
    worst = 0.0
    for a in np.linspace(0.1, 0.9, samples):
        for b in np.linspace(0.1, 0.9, samples):
            u, v = u0 + a * (u1 - u0), v0 + b * (v1 - v0)
            worst = max(worst, (nurbs.value(maps[0](u), maps[1](v)) - surface.value(u, v)).Length)
    if worst > _CHECK_TOL * model_size(arrays["poles"]):
        raise InexactConversionError(
            f"the NURBS conversion of Part.{type(surface).__name__} deviates from it "
            f"by {worst:.3g}; it cannot be converted exactly")


def bezier_surface_dict(surface):
    """Surface dict of a ``Part.BezierSurface`` (clamped knots on [0, 1]^2)."""
    poles = np.array([[(p.x, p.y, p.z) for p in row] for row in surface.getPoles()])
    du, dv = surface.UDegree, surface.VDegree
    knots_u = [0.0] * (du + 1) + [1.0] * (du + 1)
    knots_v = [0.0] * (dv + 1) + [1.0] * (dv + 1)
    return surface_dict(poles, surface.getWeights(), knots_u, knots_v, du, dv)
