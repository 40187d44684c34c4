# SPDX-License-Identifier: GPL-3.0-or-later
"""Slow, obviously-correct NURBS evaluation, independent of OpenCASCADE and
of the code under test.

Cox-de Boor recursion on the extended knot vector. Periodic vectors follow the
solver convention of docs/architecture.md: knots t[0..n] of one period,
extended by t[i + n] = t[i] + T, and the first non-empty span [t0, next knot]
is influenced by poles 0..degree.
"""

import numpy as np


class KnotVector:
    """Extended knots of one direction and the pole carried by each basis
    function.

    Parameters
    ----------
    knots : sequence of float
        Solver convention: n + degree + 1 values, or n + 1 if periodic.
    degree : int
    periodic : bool
    n : int
        Number of poles.
    """

    def __init__(self, knots, degree, periodic, n):
        knots = [float(k) for k in knots]
        self.degree, self.periodic, self.n = degree, periodic, n
        if not periodic:
            assert len(knots) == n + degree + 1
            self.ext, self.first_index = knots, 0
            self.lo, self.hi = knots[degree], knots[n]
            return
        assert len(knots) == n + 1
        self.period = knots[n] - knots[0]
        self.lo, self.hi = knots[0], knots[n]
        pad = 2 * (degree + 1) + n
        self.first_index = -pad  # ext[j] is extended knot number j - pad
        self.ext = [knots[i % n] + (i // n) * self.period for i in range(-pad, n + pad)]
        # The last copy of t0 starts the first non-empty span; the basis
        # function number (that index - degree) belongs to pole 0.
        self.last_t0 = knots[:n].count(knots[0]) - 1

    def pole(self, j):
        """Pole index of the basis function starting at ext[j]."""
        if not self.periodic:
            return j
        i = j + self.first_index
        return (i - (self.last_t0 - self.degree)) % self.n

    def reduce(self, u):
        """Parameter moved into the base period (periodic) or the domain."""
        if self.periodic:
            return self.lo + (u - self.lo) % self.period
        assert self.lo - 1e-9 <= u <= self.hi + 1e-9, (u, self.lo, self.hi)
        return min(max(u, self.lo), self.hi)

    def span(self, u):
        """Index s of the non-empty span [ext[s], ext[s+1]) holding u; at the
        right end of a non-periodic domain, the last non-empty span."""
        ext = self.ext
        candidates = [s for s in range(len(ext) - 1) if ext[s] < ext[s + 1] and ext[s] <= u]
        if not self.periodic:
            candidates = [s for s in candidates if s < self.n]
        return max(candidates)

    def basis(self, u):
        """All n basis values at u, summed per pole: shape (n,)."""
        u = self.reduce(u)
        s = self.span(u)
        values = np.zeros(self.n)
        for j in range(len(self.ext) - self.degree - 1):
            values[self.pole(j)] += _cox_de_boor(self.ext, j, self.degree, u, s)
        return values


def _cox_de_boor(t, i, p, u, span):
    """N_{i,p}(u) by the textbook recursion; N_{i,0} = 1 only on ``span``."""
    if p == 0:
        return 1.0 if i == span else 0.0
    value = 0.0
    if t[i + p] > t[i]:
        value += (u - t[i]) / (t[i + p] - t[i]) * _cox_de_boor(t, i, p - 1, u, span)
    if t[i + p + 1] > t[i + 1]:
        value += (t[i + p + 1] - u) / (t[i + p + 1] - t[i + 1]) * _cox_de_boor(t, i + 1, p - 1, u, span)
    return value


def curve_point(arrays, u):
    """Point of a (rational) curve dict at u: shape (dim,)."""
    poles, weights = np.asarray(arrays["poles"]), np.asarray(arrays["weights"])
    kv = KnotVector(arrays["knots"], arrays["degree"], arrays["periodic"], len(poles))
    nw = kv.basis(u) * weights
    return nw @ poles / nw.sum()


def surface_point(arrays, u, v):
    """Point of a (rational) surface dict at (u, v): shape (3,)."""
    poles, weights = np.asarray(arrays["poles"]), np.asarray(arrays["weights"])
    nu, nv = weights.shape
    bu = KnotVector(arrays["knots_u"], arrays["degree_u"], arrays["periodic_u"], nu).basis(u)
    bv = KnotVector(arrays["knots_v"], arrays["degree_v"], arrays["periodic_v"], nv).basis(v)
    nw = np.outer(bu, bv) * weights
    return np.einsum("ij,ijk->k", nw, poles) / nw.sum()


def domain(knots, degree, periodic):
    """(first, last) parameter of a solver knot vector."""
    if periodic:
        return float(knots[0]), float(knots[-1])
    return float(knots[degree]), float(knots[len(knots) - degree - 1])


def sample_parameters(knots, degree, periodic, count=23, beyond=True):
    """Parameters to test: a uniform sweep, each distinct knot +- tiny offsets,
    and (periodic) values across the seam, outside the base period."""
    lo, hi = domain(knots, degree, periodic)
    span = hi - lo
    params = list(np.linspace(lo, hi, count))
    for k in sorted(set(float(x) for x in knots)):
        for d in (-1e-9, -1e-13, 0.0, 1e-13, 1e-9):
            params.append(k + d * span)
    if periodic and beyond:
        params += [hi + 0.01 * span, hi + 0.37 * span, lo - 0.2 * span, hi + 1e-12 * span,
                   lo - 1e-12 * span, hi + 2.5 * span]
    else:
        params = [min(max(p, lo), hi) for p in params]
    return params
