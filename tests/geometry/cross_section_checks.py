# SPDX-License-Identifier: GPL-3.0-or-later
"""Independent measurements for the sweep and swing tests (not tests themselves).

Everything here evaluates through OpenCASCADE (the Part face or curve) or by
plain finite differences, never through the code under test.
"""

import numpy as np

GAUSS_POINTS = 16


def _gauss(a, b, n=GAUSS_POINTS):
    x, w = np.polynomial.legendre.leggauss(n)
    return a + (b - a) * (x + 1) / 2, w * (b - a) / 2


def _spans(knots):
    return [(a, b) for a, b in zip(knots[:-1], knots[1:]) if b > a]


def volume_x_flux(face):
    """∫∫ x (x_u × x_v)_x du dv over a B-spline face: the volume it bounds with caps
    whose normals have no x component (divergence theorem with F = (x, 0, 0)).
    Gauss quadrature per knot span, OpenCASCADE's evaluation; sign per orientation."""
    s = face.Surface
    total = 0.0
    for a, b in _spans(s.getUKnots()):
        us, wu = _gauss(a, b)
        for c, d in _spans(s.getVKnots()):
            vs, wv = _gauss(c, d)
            for u, wi in zip(us, wu):
                for v, wj in zip(vs, wv):
                    p = s.value(u, v)
                    du, dv = s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
                    total += wi * wj * p.x * (du.y * dv.z - du.z * dv.y)
    return -total if face.Orientation == "Reversed" else total


def curve_quadrature(curve, f, n=GAUSS_POINTS):
    """∫ f(point, derivative) dt over a Part curve's knot spans (OpenCASCADE evaluation)."""
    knots = curve.getKnots()
    total = 0.0
    for a, b in _spans(knots):
        ts, ws = _gauss(a, b, n)
        for t, w in zip(ts, ws):
            total += w * f(np.array(curve.value(t)), np.array(curve.getD1(t)[1]))
    return total


def enclosed_area_xy(curve):
    """Signed area enclosed by a closed Part curve in the XY plane: ½ ∮ x dy - y dx."""
    return curve_quadrature(curve, lambda x, d: 0.5 * (x[0] * d[1] - x[1] * d[0]))


def finite_difference_jacobian(function, p, h):
    """(len(function(p)), len(p)) central differences of a vector function."""
    columns = []
    for m in range(p.size):
        plus, minus = p.copy(), p.copy()
        plus[m] += h[m]
        minus[m] -= h[m]
        columns.append((function(plus) - function(minus)) / (2 * h[m]))
    return np.array(columns).T
