# SPDX-License-Identifier: GPL-3.0-or-later
"""Making closed curves compatible: one degree, one knot vector, one set of weights.

The skinned surface needs every shape on the same v basis (its rows of control points).
Exact first: degree elevation to the highest degree and knot insertion up to the union of
the knot vectors (both done by OpenCASCADE, which keeps the curve). If the weights still
differ (e.g. an ellipse, rational, against a polygon), every rational shape is
re-approximated by a polynomial periodic cubic B-spline on its own knots (least squares
at corresponding parameters, spans subdivided until the deviation is below
``tolerance``) and the exact step is repeated; the deviations are reported.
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

FIT_DEGREE = 3


def fit_knots(loop, pieces):
    """Periodic cubic knots (solver convention) on the loop's own knots, each span cut into
    ``pieces``: a knot of multiplicity m in degree p keeps its continuity C^(p-m) with
    multiplicity m + 3 - p (so corners of a polygon or the C0 joints of a wire stay)."""
    values, mults = np.unique(loop.knots[:-1], return_counts=True)
    ends = np.append(values, 1.0)
    knots = []
    for value, mult, nxt in zip(values, mults, ends[1:]):
        keep = int(np.clip(mult + FIT_DEGREE - loop.degree, 1, FIT_DEGREE))
        knots.extend([value] * keep)
        knots.extend(value + (nxt - value) * np.arange(1, pieces) / pieces)
    return np.append(knots, 1.0)


def fit_basis(solver, knots, params):
    """(k, n) values of the periodic cubic B-splines on ``knots`` at ``params``."""
    n = len(knots) - 1
    curve = solver.Curve(np.zeros((n, 3)), np.ones(n), knots, FIT_DEGREE, periodic=True)
    return np.array([curve.jacobian(float(v))[0, 0::4] for v in params])


def approximate(loop, tolerance, max_poles):
    """(polynomial cubic Loop, deviation mm): least squares at 6 samples per pole on the
    loop's own knots refined, the deviation measured at 7 points between samples;
    the spans are subdivided further until the tolerance or ``max_poles`` is reached."""
    from ..features._solver import require_solver
    solver = require_solver()
    pieces = max(1, int(np.ceil(2 * loop.count / len(np.unique(loop.knots[:-1])))))
    while True:
        knots = fit_knots(loop, pieces)
        n = len(knots) - 1
        samples = np.arange(6 * n) / (6 * n)
        check = (samples[:, None] + np.arange(1, 8)[None, :] / (8 * 6 * n)).ravel()
        poles, *_ = np.linalg.lstsq(fit_basis(solver, knots, samples), loop.values(samples),
                                    rcond=None)
        deviation = float(np.linalg.norm(fit_basis(solver, knots, check) @ poles
                                         - loop.values(check), axis=1).max())
        fit = Loop(poles, np.ones(n), knots, FIT_DEGREE)
        if deviation <= tolerance or 2 * n > max_poles:
            return fit, deviation
        pieces *= 2
