# SPDX-License-Identifier: GPL-3.0-or-later
"""Least-squares B-spline approximation of a deformed curve or surface, refined
until a tolerance is met at check points that take no part in the fit.

The deformed geometry x -> F(C(t)) (or F(S(u, v))) keeps the parametrization of
the original, so that the 2D curves of the faces stay valid: the approximation
is fitted in the same parameters. Cubic pieces (degree 3) on the original's own
knots (where it is less smooth) plus uniform subdivisions; spans whose error
exceeds the tolerance are halved until every check point is within it. The
error reported is the largest distance at the check points: the midpoints
between the fitting samples.
"""

import numpy as np

from ._ffd_basis import basis_matrix, local_basis, tensor_grid
from ._ffd_errors import FFDFailure

DEGREE = 3
SAMPLES_PER_SPAN = 4  # fitting samples inside each span
MAX_ROUNDS = 16


class Breaks:
    """Distinct knots ``x`` of a clamped cubic and the multiplicity ``m`` of each
    interior one (the ends are clamped): 1 where the approximated function is
    smooth, more where the original geometry is only C1 or C0 (e.g. the double
    knots of a rational circle), so that the cubic may bend there as it does."""

    def __init__(self, x, m):
        self.x = np.asarray(x, float)
        self.m = np.asarray(m, int)

    @property
    def spans(self):
        return self.x.size - 1

    @property
    def poles(self):
        return int(self.m[1:-1].sum()) + DEGREE + 1

    def knots(self):
        mults = np.concatenate([[DEGREE + 1], self.m[1:-1], [DEGREE + 1]])
        return np.repeat(self.x, mults)

    def mults(self):
        return np.concatenate([[DEGREE + 1], self.m[1:-1], [DEGREE + 1]])

    def split(self, bad):
        """Halve the spans ``bad`` (indices); None when none is left to halve."""
        widths = np.diff(self.x)
        bad = bad[widths[bad] > 1e-7 * (self.x[-1] - self.x[0])]
        if bad.size == 0:
            return None
        x = np.concatenate([self.x, self.x[bad] + 0.5 * widths[bad]])
        m = np.concatenate([self.m, np.ones(bad.size, int)])
        order = np.argsort(x, kind="stable")
        return Breaks(x[order], m[order])


def initial_breaks(a, b, knots=(), continuity=(), pieces=4):
    """Breaks on [a, b]: ``pieces`` equal spans and the original geometry's knots
    inside, each with the multiplicity that gives a cubic the continuity order
    ``continuity`` (degree - multiplicity in the original) it has there."""
    x = list(np.linspace(a, b, pieces + 1))
    m = [1] * len(x)
    for k, c in zip(np.asarray(knots, float), np.asarray(continuity, int)):
        if a < k < b:
            x.append(float(k))
            m.append(int(np.clip(DEGREE - c, 1, DEGREE)))
    order = np.argsort(x, kind="stable")
    x, m = np.array(x)[order], np.array(m)[order]
    keep_x, keep_m = [x[0]], [m[0]]
    for xi, mi in zip(x[1:], m[1:]):
        if xi - keep_x[-1] > 1e-9 * (b - a):
            keep_x.append(xi)
            keep_m.append(mi)
        else:
            keep_m[-1] = max(keep_m[-1], mi)
    keep_x[-1] = b
    return Breaks(keep_x, keep_m)


def _samples(breaks):
    breaks = breaks.x if isinstance(breaks, Breaks) else breaks
    """(fitting samples, check points, span of each check point, span before it).

    The samples lie inside the spans; the check points are the break points
    (the ends of the range among them: where neighbouring faces and edges meet)
    and the midpoints between samples, so none of them takes part in the fit.
    """
    count = SAMPLES_PER_SPAN
    lo, width = breaks[:-1], np.diff(breaks)
    inner = (np.arange(count) + 0.5) / count
    fit = (lo[:, None] + inner[None, :] * width[:, None]).ravel()
    between = np.arange(count) / count  # 0 (the break) and the midpoints between samples
    check = np.concatenate([(lo[:, None] + between[None, :] * width[:, None]).ravel(), breaks[-1:]])
    span = np.concatenate([np.repeat(np.arange(lo.size), count), [lo.size - 1]])
    before = np.where(np.arange(check.size) % count == 0, span - 1, span)
    before[-1] = lo.size - 1
    return fit, check, (span, np.maximum(before, 0))


class Spline:
    """A non-rational clamped cubic B-spline on ``breaks`` (a Breaks per
    parameter); ``poles`` (n, dim) for a curve, (nu, nv, 3) for a surface."""

    def __init__(self, breaks, poles):
        self.breaks = list(breaks)
        self.poles = poles
        self.degree = DEGREE
        self.knots = [b.knots() for b in self.breaks]

    def curve_points(self, t):
        first, values = local_basis(self.knots[0], self.degree, t)
        out = np.zeros((first.size, self.poles.shape[1]))
        for a in range(self.degree + 1):
            out += values[:, a:a + 1] * self.poles[first + a]
        return out

    def surface_points(self, uv):
        """Values (k, 3) at scattered parameters uv (k, 2)."""
        uv = np.asarray(uv, float).reshape(-1, 2)
        fu, nu = local_basis(self.knots[0], self.degree, uv[:, 0])
        fv, nv = local_basis(self.knots[1], self.degree, uv[:, 1])
        out = np.zeros((uv.shape[0], 3))
        for a in range(self.degree + 1):
            for b in range(self.degree + 1):
                out += (nu[:, a] * nv[:, b])[:, None] * self.poles[fu + a, fv + b]
        return out

    def surface_grid(self, us, vs):
        return tensor_grid(basis_matrix(self.knots[0], self.degree, us), self.poles,
                           basis_matrix(self.knots[1], self.degree, vs))


def fit_curve(g, breaks, tol, max_poles=4000):
    """Spline approximating g (t (m,) -> (m, dim)) on the Breaks' range,
    interpolating both ends; returns (Spline, error at the check points)."""
    best = None
    for _ in range(MAX_ROUNDS):
        fit, check, span = _samples(breaks)
        values = g(fit)
        B = basis_matrix(breaks.knots(), DEGREE, fit)
        poles = np.zeros((B.shape[1], values.shape[1]))
        poles[0], poles[-1] = g(breaks.x[[0, -1]])
        rhs = values - np.outer(B[:, 0], poles[0]) - np.outer(B[:, -1], poles[-1])
        poles[1:-1] = np.linalg.lstsq(B[:, 1:-1], rhs, rcond=None)[0]
        spline = Spline([breaks], poles)
        errors = np.linalg.norm(spline.curve_points(check) - g(check), axis=1)
        best = (spline, float(errors.max()))
        if best[1] <= tol:
            break
        refined = breaks.split(np.nonzero(_span_max(span, errors, breaks.spans) > tol)[0])
        if refined is None or refined.poles > max_poles:
            break
        breaks = refined
    return best


def _span_max(spans, errors, count):
    """Largest error per span; a break point counts for the spans on both sides."""
    out = np.zeros(count)
    for span in spans:
        np.maximum.at(out, span, errors)
    return out


def fit_surface(G, breaks_u, breaks_v, tol, max_poles=200, closed=(False, False), collapsed=()):
    """Spline approximating G (us (mu,), vs (mv,) -> (mu, mv, 3)) on the rectangle
    of the two Breaks. ``closed[d]``: the two sides across direction d coincide
    and are made to coincide exactly; ``collapsed``: sides ("u0", "u1", "v0",
    "v1") that are single points (poles of a sphere, apex of a cone), kept so.
    Returns (Spline, error at the check points)."""
    breaks = [breaks_u, breaks_v]
    best = None
    for _ in range(MAX_ROUNDS):
        (fu, cu, su), (fv, cv, sv) = _samples(breaks[0]), _samples(breaks[1])
        values = G(fu, fv)
        Bu = basis_matrix(breaks[0].knots(), DEGREE, fu)
        Bv = basis_matrix(breaks[1].knots(), DEGREE, fv)
        # separable least squares, values = Bu P Bvᵀ: first along u for every sample v ...
        along_u = np.linalg.lstsq(Bu, values.reshape(fu.size, -1), rcond=None)[0].reshape(-1, fv.size, 3)
        poles = np.linalg.lstsq(Bv, along_u.transpose(1, 0, 2).reshape(fv.size, -1), rcond=None)[0]
        poles = poles.reshape(Bv.shape[1], Bu.shape[1], 3).transpose(1, 0, 2)
        _close(poles, closed, collapsed)
        spline = Spline(breaks, poles)
        errors = np.linalg.norm(spline.surface_grid(cu, cv) - G(cu, cv), axis=2)
        best = (spline, float(errors.max()))
        if best[1] <= tol:
            break
        # ... which also tells, with the fit along v alone, which direction lacks knots
        Cu = basis_matrix(breaks[0].knots(), DEGREE, cu)
        Cv = basis_matrix(breaks[1].knots(), DEGREE, cv)
        error_u = np.linalg.norm(tensor_grid(Cu, along_u, np.eye(fv.size)) - G(cu, fv), axis=2).max(axis=1)
        along_v = np.linalg.lstsq(Bv, values.transpose(1, 0, 2).reshape(fv.size, -1), rcond=None)[0]
        along_v = along_v.reshape(-1, fu.size, 3).transpose(1, 0, 2)
        error_v = np.linalg.norm(tensor_grid(np.eye(fu.size), along_v, Cv) - G(fu, cv), axis=2).max(axis=0)
        bad_u = _span_max(su, error_u, breaks[0].spans) > 0.5 * tol
        bad_v = _span_max(sv, error_v, breaks[1].spans) > 0.5 * tol
        if not bad_u.any() and not bad_v.any():  # neither alone: refine where the product misses
            bad_u = _span_max(su, errors.max(axis=1), breaks[0].spans) > tol
            bad_v = _span_max(sv, errors.max(axis=0), breaks[1].spans) > tol
        new_u = breaks[0].split(np.nonzero(bad_u)[0]) or breaks[0]
        new_v = breaks[1].split(np.nonzero(bad_v)[0]) or breaks[1]
        if (new_u is breaks[0] and new_v is breaks[1]) or max(new_u.poles, new_v.poles) > max_poles:
            break
        breaks = [new_u, new_v]
    return best


def _close(poles, closed, collapsed):
    if closed[0]:
        poles[0] = poles[-1] = 0.5 * (poles[0] + poles[-1])
    if closed[1]:
        poles[:, 0] = poles[:, -1] = 0.5 * (poles[:, 0] + poles[:, -1])
    rows = {"u0": (0, slice(None)), "u1": (-1, slice(None)), "v0": (slice(None), 0), "v1": (slice(None), -1)}
    for side in collapsed:
        row = rows[side]
        poles[row] = poles[row].mean(axis=0)


def require(spline_and_error, tol, what):
    """The spline, or FFDFailure when its error exceeds the tolerance."""
    spline, error = spline_and_error
    if error > tol:
        raise FFDFailure("%s: the deformed geometry cannot be approximated within %.3g mm "
                         "(best %.3g mm); raise the tolerance or deform less sharply" % (what, tol, error))
    return spline, error
