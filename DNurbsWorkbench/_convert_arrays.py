# SPDX-License-Identifier: GPL-3.0-or-later
"""Validated NURBS array bundles (the dicts the public functions return).

Curve dict: ``poles`` (n, dim) float64, ``weights`` (n,), ``knots`` (solver
convention, see _convert_knots), ``degree`` int, ``periodic`` bool.

Surface dict: ``poles`` (nu, nv, 3), ``weights`` (nu, nv), ``knots_u``,
``knots_v``, ``degree_u``, ``degree_v``, ``periodic_u``, ``periodic_v``.
"""

from ._convert_knots import check_knots, check_pole_count
from ._convert_validate import (MAX_DEGREE, as_degree, as_flag, as_poles,
                                as_weights)


def curve_dict(poles, weights, knots, degree, periodic=False, dim=3,
               max_degree=MAX_DEGREE):
    """Validate curve arrays and return them as a curve dict.

    Parameters
    ----------
    poles : array_like, shape (n, dim)
    weights : array_like, shape (n,)
    knots : array_like, shape (n + degree + 1,), or (n + 1,) if periodic
    degree : int, 1..max_degree
    periodic : bool
    dim : int
        3 for space curves, 2 for curves in a surface's parameter plane.
    max_degree : int
        25 (OpenCASCADE) by default; pass 5 when the result feeds the solver.

    Returns
    -------
    dict
        Fresh float64 arrays; raises ConversionError on invalid input.
    """
    degree = as_degree(degree, "degree", max_degree)
    periodic = as_flag(periodic, "periodic")
    poles = as_poles(poles, ("n",), dim)
    n = poles.shape[0]
    check_pole_count(n, degree, periodic)
    weights = as_weights(weights, (n,))
    knots = check_knots(knots, n, degree, periodic)
    return dict(poles=poles, weights=weights, knots=knots, degree=degree,
                periodic=periodic)


def surface_dict(poles, weights, knots_u, knots_v, degree_u, degree_v,
                 periodic_u=False, periodic_v=False, max_degree=MAX_DEGREE):
    """Validate tensor-product surface arrays and return a surface dict.

    Parameters
    ----------
    poles : array_like, shape (nu, nv, 3)
        ``poles[i, j]``: i along u, j along v (row-major, v fastest).
    weights : array_like, shape (nu, nv)
    knots_u : array_like, shape (nu + degree_u + 1,), or (nu + 1,) if periodic_u
    knots_v : array_like, shape (nv + degree_v + 1,), or (nv + 1,) if periodic_v
    degree_u, degree_v : int, 1..max_degree
    periodic_u, periodic_v : bool
    max_degree : int

    Returns
    -------
    dict
    """
    degree_u = as_degree(degree_u, "degree_u", max_degree)
    degree_v = as_degree(degree_v, "degree_v", max_degree)
    periodic_u = as_flag(periodic_u, "periodic_u")
    periodic_v = as_flag(periodic_v, "periodic_v")
    poles = as_poles(poles, ("nu", "nv"), 3)
    nu, nv = poles.shape[:2]
    check_pole_count(nu, degree_u, periodic_u, "poles (u direction)")
    check_pole_count(nv, degree_v, periodic_v, "poles (v direction)")
    weights = as_weights(weights, (nu, nv))
    knots_u = check_knots(knots_u, nu, degree_u, periodic_u, "knots_u")
    knots_v = check_knots(knots_v, nv, degree_v, periodic_v, "knots_v")
    return dict(poles=poles, weights=weights, knots_u=knots_u, knots_v=knots_v,
                degree_u=degree_u, degree_v=degree_v, periodic_u=periodic_u,
                periodic_v=periodic_v)
