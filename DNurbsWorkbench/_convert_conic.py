# SPDX-License-Identifier: GPL-3.0-or-later
"""Exact rational quadratic NURBS of conic arcs, in any dimension.

Used for 2D curves (FreeCAD 0.20's Geom2d ``toBSpline`` approximates conics
with degree-8 polynomials). The layout is the one OpenCASCADE's
``Convert_TgtThetaOver2`` gives space conics (measured, docs/conversion.md):
an arc of parameter length L is split into ceil(L / (5 pi / 6)) equal spans,
the knots are the conic's own parameters at the span ends, end knots have
multiplicity 3 and inner knots 2; a full ellipse is periodic with 3 spans.

The parameter inside a span is not the conic's angle: ``circular_parameter``
maps an angle to the NURBS parameter (used to carry trimming curves over).
"""

import math

import numpy as np

_MAX_SPAN = 5.0 * math.pi / 6.0  # OpenCASCADE's largest span (measured)


def _span_count(length):
    return max(1, math.ceil(length / _MAX_SPAN - 1e-12))


def _breaks(first, last, count):
    breaks = [first + (last - first) * i / count for i in range(count + 1)]
    breaks[-1] = last
    return breaks


def ellipse_arc(center, axis_x, axis_y, first, last, periodic=False):
    """Exact NURBS of E(t) = center + cos(t) axis_x + sin(t) axis_y, t in [first, last].

    Parameters
    ----------
    center, axis_x, axis_y : array_like, shape (dim,)
        Centre and the two conjugate semi-axis vectors (any lengths, any
        handedness: a clockwise circle simply has axis_y = -perp(axis_x)).
    first, last : float
        Parameter range, ``last - first <= 2 pi``.
    periodic : bool
        Return the periodic form (only when last - first is one full turn).

    Returns
    -------
    dict
        Curve dict: poles (n, dim), weights (n,), knots (solver convention),
        degree 2, periodic.
    """
    count = 3 if periodic else _span_count(last - first)
    return _conic(np.cos, np.sin, count, center, axis_x, axis_y, first, last, periodic)


def hyperbola_arc(center, axis_x, axis_y, first, last):
    """Exact NURBS of H(t) = center + cosh(t) axis_x + sinh(t) axis_y on [first, last].

    Returns
    -------
    dict
        Curve dict, degree 2, non-periodic, one span (as OpenCASCADE does).
    """
    return _conic(np.cosh, np.sinh, 1, center, axis_x, axis_y, first, last, False)


def _conic(cos, sin, count, center, axis_x, axis_y, first, last, periodic):
    center, axis_x, axis_y = (np.asarray(a, dtype=np.float64) for a in (center, axis_x, axis_y))
    breaks = _breaks(first, last, count)
    poles, weights = [], []
    for a, b in zip(breaks[:-1], breaks[1:]):
        half, mid = 0.5 * (b - a), 0.5 * (a + b)
        # Shoulder pole: intersection of the end tangents; weight cos(half)
        # (cosh for the hyperbola) makes the rational arc the conic itself.
        poles += [center + cos(a) * axis_x + sin(a) * axis_y,
                  center + (cos(mid) * axis_x + sin(mid) * axis_y) / cos(half)]
        weights += [1.0, float(cos(half))]
    inner = [k for k in breaks[1:-1] for _ in range(2)]
    if periodic:
        knots = [breaks[0]] * 2 + inner + [breaks[-1]]
    else:
        poles.append(center + cos(last) * axis_x + sin(last) * axis_y)
        weights.append(1.0)
        knots = [breaks[0]] * 3 + inner + [breaks[-1]] * 3
    return dict(poles=np.array(poles), weights=np.array(weights),
                knots=np.array(knots, dtype=np.float64), degree=2, periodic=bool(periodic))


def parabola_arc(origin, axis_x, axis_y, first, last):
    """Exact NURBS of P(t) = origin + t^2 axis_x + t axis_y on [first, last].

    A parabola is a polynomial quadratic: one Bezier span whose parameter
    equals the parabola's own parameter t.

    Returns
    -------
    dict
        Curve dict, degree 2, unit weights, knots [first]*3 + [last]*3.
    """
    origin, axis_x, axis_y = (np.asarray(a, dtype=np.float64) for a in (origin, axis_x, axis_y))
    mid = 0.5 * (first + last)

    def at(t):
        return origin + t * t * axis_x + t * axis_y

    p0, p2 = at(first), at(last)
    p1 = 2.0 * at(mid) - 0.5 * (p0 + p2)
    return dict(poles=np.array([p0, p1, p2]), weights=np.ones(3),
                knots=np.array([first] * 3 + [last] * 3, dtype=np.float64),
                degree=2, periodic=False)


def circular_parameter(angle, breaks):
    """NURBS parameter of a point given by its angle on a tan(theta/2) arc.

    Inside a span [a, b] of a rational quadratic circle (weights 1, cos(h), 1,
    h = (b - a) / 2) the local parameter s in [0, 1] and the angle satisfy
    tan((theta - m) / 2) = (2 s - 1) tan(h / 2), m = (a + b) / 2. Knots sit
    at the span-end angles, so the NURBS parameter is a + s (b - a).

    Parameters
    ----------
    angle : float
        Angle in the conic's own parameter; values outside the breaks use
        the nearest end span (tolerance overshoot of trimming curves).
    breaks : sequence of float
        Distinct knots of that direction (the span-end angles), increasing.

    Returns
    -------
    float
    """
    return _conic_parameter(angle, breaks, math.tan)


def hyperbolic_parameter(t, breaks):
    """As :func:`circular_parameter` for a hyperbola arc (weights 1, cosh(h), 1):
    tanh((t - m) / 2) = (2 s - 1) tanh(h / 2)."""
    return _conic_parameter(t, breaks, math.tanh)


def _conic_parameter(angle, breaks, tan):
    for knot in breaks:
        if abs(angle - knot) <= 4.0 * math.ulp(max(abs(knot), 1.0)):
            return float(knot)
    i = int(np.clip(np.searchsorted(breaks, angle) - 1, 0, len(breaks) - 2))
    a, b = breaks[i], breaks[i + 1]
    half, mid = 0.5 * (b - a), 0.5 * (a + b)
    sigma = tan(0.5 * (angle - mid)) / tan(0.5 * half)
    return mid + sigma * half
