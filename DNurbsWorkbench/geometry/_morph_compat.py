# SPDX-License-Identifier: GPL-3.0-or-later
"""Making closed curves compatible: one degree, one knot vector, one set of weights.

The skinned surface needs every shape on the same v basis (its rows of control points).
Exact first: degree elevation to the highest degree and knot insertion up to the union of
the knot vectors (both done by OpenCASCADE, which keeps the curve). If the weights still
differ (e.g. an ellipse, rational, against a polygon), every rational shape is
re-approximated by a polynomial periodic cubic B-spline (least squares at corresponding
parameters, poles doubled until the deviation is below ``tolerance``) and the exact step is
repeated; the deviations are reported.
"""

import numpy as np

from ._morph_errors import MorphError
from ._morph_loop import Loop

KNOT_MATCH = 1e-10       # knots closer than this (in [0, 1]) are the same knot
WEIGHT_MATCH = 1e-12     # relative difference of weights that are the same


def compatible(loops, names, tolerance, max_poles=400):
    """(loops on one basis, deviations (mm, per loop; 0 where exact), method).

    ``method`` is "exact" or "approximated"; a deviation is the largest distance between
    the approximation and the shape at the same parameter."""
    refined = refine(loops)
    if same_weights(refined):
        return refined, [0.0] * len(loops), "exact"
    fitted, deviations = [], []
    for loop, name in zip(loops, names):
        if is_rational(loop):
            fit, deviation = approximate(loop, tolerance, max_poles)
            if deviation > tolerance:
                raise MorphError(f"{name}: its approximation by {max_poles} poles deviates "
                                 f"{deviation:.3g} mm, above the tolerance {tolerance:.3g} mm; "
                                 "raise the tolerance or max_poles")
            fitted.append(fit)
            deviations.append(deviation)
        else:
            fitted.append(loop)
            deviations.append(0.0)
    refined = refine(fitted)
    if not same_weights(refined):
        raise MorphError("internal: weights differ after re-approximation")
    return refined, deviations, "approximated"


def is_rational(loop):
    w = loop.weights
    return np.abs(w - w[0]).max() > WEIGHT_MATCH * abs(w[0])


def same_weights(loops):
    w0 = loops[0].weights / loops[0].weights[0]
    return all(np.abs(l.weights / l.weights[0] - w0).max() <= WEIGHT_MATCH for l in loops[1:])


def refine(loops):
    """Every loop raised to the highest degree and refined to the union of the knots."""
    degree = max(l.degree for l in loops)
    curves = []
    for loop in loops:
        curve = loop.to_part()
        if loop.degree < degree:
            curve.increaseDegree(degree)
        curves.append(curve)
    union = _knot_union(curves)
    for curve in curves:
        have = dict(_knots_of(curve))
        for value, mult in union:
            current = next((m for u, m in have.items() if abs(u - value) <= KNOT_MATCH), 0)
            if mult > current:
                curve.insertKnot(value, mult - current, KNOT_MATCH)
    out = [Loop.from_part(c) for c in curves]
    reference = out[0].knots
    for loop in out[1:]:
        if loop.knots.shape != reference.shape or np.abs(loop.knots - reference).max() > 1e-9:
            raise MorphError("internal: knot refinement did not give one knot vector")
        loop.knots = reference.copy()  # equal up to rounding: share one array
    return out


def _knots_of(curve):
    """(value, multiplicity) of the distinct knots in [0, 1) of a periodic curve."""
    return list(zip(curve.getKnots()[:-1], curve.getMultiplicities()[:-1]))


def _knot_union(curves):
    union = []
    for curve in curves:
        for value, mult in _knots_of(curve):
            for k, (u, m) in enumerate(union):
                if abs(u - value) <= KNOT_MATCH:
                    union[k] = (u, max(m, mult))
                    break
            else:
                union.append((value, mult))
    return sorted(union)


# --- re-approximation ---------------------------------------------------------------

def uniform_cubic_basis(params, n):
    """(k, n) values of the n periodic uniform cubic B-splines on knots i / n at params in
    [0, 1); span [i/n, (i+1)/n] is influenced by poles i..i+3 (mod n), the solver's and
    OpenCASCADE's numbering of periodic poles."""
    x = np.asarray(params, float) % 1.0 * n
    span = np.minimum(np.floor(x).astype(int), n - 1)
    s = x - span
    local = np.stack([(1 - s) ** 3, 3 * s ** 3 - 6 * s ** 2 + 4,
                      -3 * s ** 3 + 3 * s ** 2 + 3 * s + 1, s ** 3], axis=1) / 6.0
    basis = np.zeros((len(x), n))
    rows = np.arange(len(x))
    for i in range(4):
        np.add.at(basis, (rows, (span + i) % n), local[:, i])
    return basis


def approximate(loop, tolerance, max_poles):
    """(polynomial cubic Loop, deviation mm): least squares at 8 samples per pole, the
    deviation measured at the midpoints between those samples."""
    n = max(8, 2 * loop.count)
    while True:
        n = min(n, max_poles)
        fit_at = np.arange(8 * n) / (8 * n)
        check_at = fit_at + 0.5 / (8 * n)
        poles, *_ = np.linalg.lstsq(uniform_cubic_basis(fit_at, n), loop.values(fit_at),
                                    rcond=None)
        fit = Loop(poles, np.ones(n), np.arange(n + 1) / n, 3)
        deviation = float(np.linalg.norm(uniform_cubic_basis(check_at, n) @ poles
                                         - loop.values(check_at), axis=1).max())
        if deviation <= tolerance or n >= max_poles:
            return fit, deviation
        n *= 2
