# SPDX-License-Identifier: GPL-3.0-or-later
"""An independent reference for trimmed energies: eq. (15) integrated over the exact
trimmed region (circles, straight-sided polygons) of a non-rational B-spline surface.

Shares no code with DNurbs: the surface is evaluated with scipy's B-splines, and
the region is integrated element by element in vertical slices: adaptive
Gauss-Kronrod (scipy.integrate.quad) in u, with break points where the region's
boundary turns or meets the element's sides, and Gauss-Legendre in v on the
exact inside intervals of each line u = const (the integrand is a polynomial of
degree <= 6 in v inside an element, so 8 points are exact).
"""

import numpy as np
import scipy.integrate
from scipy.interpolate import BSpline


def open_knots(n, p):
    return np.r_[[0.0] * p, np.linspace(0.0, 1.0, n - p + 1), [1.0] * p]


def waved_poles(n, p, seed=7, amplitude=0.08):
    """(n, n, 3) poles: Greville points of [0, 1]^2 moved a little in x, y and waved in z."""
    knots = open_knots(n, p)
    g = np.array([knots[i + 1:i + p + 1].mean() for i in range(n)])
    rng = np.random.RandomState(seed)
    poles = np.zeros((n, n, 3))
    poles[..., 0] = g[:, None] + amplitude * 0.3 * rng.uniform(-1, 1, (n, n))
    poles[..., 1] = g[None, :] + amplitude * 0.3 * rng.uniform(-1, 1, (n, n))
    poles[..., 2] = amplitude * rng.uniform(-1, 1, (n, n))
    return poles, knots


class Surface:
    """s(u, v) = sum P_ij N_i(u) N_j(v) with derivatives, on scipy's B-splines."""

    def __init__(self, poles, knots, p):
        n = poles.shape[0]
        self.P = poles
        basis = BSpline(knots, np.eye(n), p)
        self.basis = [basis, basis.derivative(1), basis.derivative(2)]

    def density(self, u, v, tension, rigidity):
        """The integrand of eq. (15) (without the 1/2) at one u and an array of v."""
        bu = [b(u) for b in self.basis]           # (n,)
        bv = [b(v) for b in self.basis]           # (len(v), n)

        def term(i, j):
            return np.einsum("i,kj,ijx->kx", bu[i], bv[j], self.P)

        su, sv, suu, suv, svv = term(1, 0), term(0, 1), term(2, 0), term(1, 1), term(0, 2)
        a11, a22 = tension
        b11, b12, b22 = rigidity
        return (a11 * (su ** 2).sum(1) + a22 * (sv ** 2).sum(1) + b11 * (suu ** 2).sum(1)
                + b12 * (suv ** 2).sum(1) + b22 * (svv ** 2).sum(1))


class Annulus:
    """{R_in <= |(u, v) - c| <= R_out}."""

    def __init__(self, center, r_out, r_in):
        self.c, self.radii = np.asarray(center, float), (r_out, r_in)

    def intervals(self, u):
        def half(r):
            d = r * r - (u - self.c[0]) ** 2
            return np.sqrt(d) if d > 0 else None

        h_out, h_in = half(self.radii[0]), half(self.radii[1])
        if h_out is None:
            return []
        cy = self.c[1]
        if h_in is None:
            return [(cy - h_out, cy + h_out)]
        return [(cy - h_out, cy - h_in), (cy + h_in, cy + h_out)]

    def breaks(self, v_lines):
        out = []
        for r in self.radii:
            out += [self.c[0] - r, self.c[0] + r]
            for y in v_lines:
                d = r * r - (y - self.c[1]) ** 2
                if d > 0:
                    out += [self.c[0] - np.sqrt(d), self.c[0] + np.sqrt(d)]
        return out


class Polygon:
    """A convex polygon (k, 2)."""

    def __init__(self, vertices):
        self.V = np.asarray(vertices, float)

    def edges(self):
        return zip(self.V, np.roll(self.V, -1, axis=0))

    def intervals(self, u):
        vs = []
        for a, b in self.edges():
            if a[0] != b[0] and min(a[0], b[0]) <= u <= max(a[0], b[0]):
                vs.append(a[1] + (u - a[0]) / (b[0] - a[0]) * (b[1] - a[1]))
        return [(min(vs), max(vs))] if len(vs) >= 2 else []

    def breaks(self, v_lines):
        out = list(self.V[:, 0])
        for a, b in self.edges():
            for y in v_lines:
                if a[1] != b[1] and min(a[1], b[1]) <= y <= max(a[1], b[1]):
                    out.append(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]))
        return out


def energy(surface, region, spans, tension, rigidity):
    """U = 1/2 of the integral of eq. (15) over the region (elements: spans x spans)."""
    g, w = np.polynomial.legendre.leggauss(8)
    total = 0.0
    for a, b in zip(spans[:-1], spans[1:]):
        for c, d in zip(spans[:-1], spans[1:]):
            def line(u):
                value = 0.0
                for lo, hi in region.intervals(u):
                    lo, hi = max(lo, c), min(hi, d)
                    if hi > lo:
                        v = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g
                        value += 0.5 * (hi - lo) * np.dot(w, surface.density(u, v, tension, rigidity))
                return value

            points = sorted(x for x in region.breaks((c, d)) if a < x < b)
            value, _ = scipy.integrate.quad(line, a, b, points=points or None, epsabs=1e-14,
                                            epsrel=1e-13, limit=500)
            total += value
    return 0.5 * total
