# SPDX-License-Identifier: GPL-3.0-or-later
"""Exact conversion between FreeCAD Part geometry and NURBS arrays.

The arrays follow the solver's conventions (docs/architecture.md,
docs/conversion.md): poles are Cartesian, weights separate, knots flat;
a periodic direction lists the n + 1 knots of one period and its first
non-empty span is influenced by poles 0..degree, exactly as OpenCASCADE
numbers its poles, so periodic geometry converts by copying.

Curves
    curve_arrays(edge_or_curve) -> dict(poles (n, 3), weights (n,), knots,
    degree, periodic); make_bspline_curve(...) -> Part.BSplineCurve.
2D curves (trimming curves in a surface's (u, v) plane)
    curve2d_arrays(geom2d) -> dict(poles (n, 2), ...);
    make_bspline_curve2d(...) -> Part.Geom2d.BSplineCurve2d.
Surfaces
    surface_arrays(face_or_surface) -> dict(poles (nu, nv, 3), weights
    (nu, nv), knots_u, knots_v, degree_u, degree_v, periodic_u, periodic_v)
    [+ loops, trimmed for faces]; make_bspline_surface(...) ->
    Part.BSplineSurface.

Invalid input raises ConversionError (a ValueError) naming the problem.
"""

import numpy as np

import FreeCAD  # noqa: F401  (loading Part without FreeCAD first crashes)
import Part

from ._convert_arrays import curve_dict, surface_dict
from ._convert_bspline import build_curve, build_surface
from ._convert_curve import curve_arrays
from ._convert_curve2d import curve2d_arrays
from ._convert_errors import (ConversionError, InexactConversionError,
                              UnsupportedGeometryError)
from ._convert_loops import face_loops
from ._convert_surface import SURFACE_BASE, surface_over
from ._convert_validate import MAX_DEGREE, SOLVER_MAX_DEGREE

__all__ = [
    "curve_arrays", "make_bspline_curve", "curve2d_arrays", "make_bspline_curve2d",
    "surface_arrays", "make_bspline_surface", "check_curve_arrays",
    "check_surface_arrays", "ConversionError", "UnsupportedGeometryError",
    "InexactConversionError", "MAX_DEGREE", "SOLVER_MAX_DEGREE",
]

check_curve_arrays = curve_dict
check_surface_arrays = surface_dict


def _ones_like_poles(poles, weights, axes):
    """``weights``, or unit weights shaped like the first ``axes`` pole axes."""
    if weights is not None:
        return weights
    try:
        return np.ones(np.shape(poles)[:axes])
    except ValueError:  # ragged poles: let the pole check name the problem
        return None


def make_bspline_curve(poles, weights, knots, degree, periodic=False):
    """Build the ``Part.BSplineCurve`` of NURBS arrays (exact inverse of
    :func:`curve_arrays`).

    Parameters
    ----------
    poles : array_like, shape (n, 3)
    weights : array_like, shape (n,), or None for all 1
    knots : array_like, shape (n + degree + 1,), or (n + 1,) if periodic
        Solver convention; multiplicities are rebuilt from repeated values.
    degree : int, 1..25
    periodic : bool

    Returns
    -------
    Part.BSplineCurve

    Notes
    -----
    OpenCASCADE stores a constant weight vector as all 1 (same curve), so a
    round trip returns weights [1, ..., 1] for, e.g., [2, ..., 2].
    """
    weights = _ones_like_poles(poles, weights, 1)
    return build_curve(curve_dict(poles, weights, knots, degree, periodic, dim=3))


def make_bspline_curve2d(poles, weights, knots, degree, periodic=False):
    """Build a ``Part.Geom2d.BSplineCurve2d`` from arrays (poles (n, 2));
    exact inverse of :func:`curve2d_arrays`; see :func:`make_bspline_curve`."""
    weights = _ones_like_poles(poles, weights, 1)
    return build_curve(curve_dict(poles, weights, knots, degree, periodic, dim=2))


def surface_arrays(geom_or_face, bounds=None, loops=True, max_degree=MAX_DEGREE):
    """Exact NURBS arrays of a surface or of a face's surface.

    Parameters
    ----------
    geom_or_face : Part.Face or Part surface
        A face gives its surface over the face's parameter bounds
        (``face.ParameterRange``). Unbounded surfaces (planes, cylinders,
        cones, extrusions) need a face or ``bounds``.
    bounds : (u0, u1, v0, v1), optional
        Parameter bounds in the original surface's parameters.
    loops : bool
        For a face, also return its trimming loops (see Returns). Set False
        when only the surface is wanted: loops whose exact image in the
        NURBS parameter space does not exist raise InexactConversionError.
    max_degree : int
        25 (OpenCASCADE) by default; 5 when the result feeds the solver.

    Returns
    -------
    dict
        ``poles`` (nu, nv, 3), ``weights`` (nu, nv), ``knots_u``, ``knots_v``
        (solver convention), ``degree_u``, ``degree_v``, ``periodic_u``,
        ``periodic_v``. For a face with ``loops=True`` also ``loops``: a list
        of loops (outer first, counter-clockwise; holes clockwise), each a
        list of 2D curve dicts (poles (n, 2), in the NURBS parameter space,
        oriented along the loop), and ``trimmed``: whether the boundary is
        more than the rectangle of the bounds.
    """
    if isinstance(geom_or_face, Part.Face):
        face = geom_or_face
        chosen = bounds if bounds is not None else face.ParameterRange
        arrays, maps = surface_over(face.Surface, chosen)
    elif isinstance(geom_or_face, Part.Shape):
        raise ConversionError(f"expected a Part.Face or a Part surface, got a "
                              f"{geom_or_face.ShapeType}")
    elif isinstance(geom_or_face, SURFACE_BASE):
        face = None
        chosen = bounds if bounds is not None else geom_or_face.bounds()
        arrays, maps = surface_over(geom_or_face, chosen)
    else:
        raise UnsupportedGeometryError(
            f"cannot convert {type(geom_or_face).__name__} to a NURBS surface "
            "(expected a Part.Face or a Part surface)")
    result = surface_dict(max_degree=max_degree, **arrays)
    if face is not None and loops:
        result["loops"], result["trimmed"] = face_loops(face, maps, tuple(chosen))
    return result


def make_bspline_surface(poles, weights, knots_u, knots_v, degree_u, degree_v,
                         periodic_u=False, periodic_v=False, loops=None, trimmed=None):
    """Build the ``Part.BSplineSurface`` of NURBS arrays (exact inverse of
    :func:`surface_arrays`).

    Parameters
    ----------
    poles : array_like, shape (nu, nv, 3)
    weights : array_like, shape (nu, nv), or None for all 1
    knots_u, knots_v : array_like
        Solver convention per direction (see :func:`make_bspline_curve`).
    degree_u, degree_v : int, 1..25
    periodic_u, periodic_v : bool
    loops, trimmed
        Ignored; accepted so that ``make_bspline_surface(**surface_arrays(face))``
        works.

    Returns
    -------
    Part.BSplineSurface
    """
    weights = _ones_like_poles(poles, weights, 2)
    return build_surface(surface_dict(poles, weights, knots_u, knots_v, degree_u,
                                      degree_v, periodic_u, periodic_v))
