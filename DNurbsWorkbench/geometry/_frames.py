# SPDX-License-Identifier: GPL-3.0-or-later
"""Rotation-minimizing frames along a trajectory (double reflection method).

Wang, Jüttler, Zheng, Liu, "Computation of rotation minimizing frames", ACM TOG
27(1), 2008: a frame (t, r, t x r) is carried from sample to sample by two
reflections, the first in the bisecting plane of the chord, the second
aligning the reflected tangent with the next one; the error is O(h^4).

``transport(curve)`` returns sample parameters ξ (``PER_SPAN`` per knot span)
and the rotations R(ξ) = F(ξ) F(u0)ᵀ that carry the frame at the start u0 of
the curve there; they do not depend on the start frame chosen. For a closed (periodic) curve the frame that comes back
after one period differs from the start one by a twist φ about t(u0); the
twist is spread evenly over the arc length (the normal is turned back by
-φ s / L), so the frames close up and the sections turn uniformly.
"""

import numpy as np

from ._basis import rational_basis
from ._cross_section_errors import GeneratorError

PER_SPAN = 64


def sample_grid(curve, per_span=PER_SPAN):
    """Sorted parameters: ``per_span`` per knot span, both ends of the domain included."""
    return np.unique(np.concatenate([np.linspace(a, b, per_span + 1) for a, b in curve.spans(0)]))


def transport(curve, per_span=PER_SPAN, name="trajectory"):
    """(grid (g,), rotations (g, 3, 3)) carrying the start frame of ``curve`` along it."""
    grid = sample_grid(curve, per_span)
    x, t = _points_and_tangents(curve, grid, name)
    r = _reflected_normals(x, t)
    if curve.periodic:
        r = _untwisted(x, t, r)
    frames = np.stack([t, r, np.cross(t, r)], axis=2)  # columns t, r, b: (g, 3, 3)
    return grid, frames @ frames[0].T


def _points_and_tangents(curve, grid, name):
    poles = curve.poles
    x, tangent = rational_basis(curve, grid) @ poles, rational_basis(curve, grid, term=1) @ poles
    speed = np.linalg.norm(tangent, axis=1)
    scale = max(float(np.max(speed)), 1e-300)
    if np.min(speed) <= 1e-12 * scale:
        u = grid[int(np.argmin(speed))]
        raise GeneratorError("%s has no tangent direction at u = %.4g (it stops there): a sweep "
                             "needs a regular trajectory" % (name, u))
    return x, tangent / speed[:, None]


def _reflected_normals(x, t):
    """Normals r_i carried by r_{i+1} = H2_i H1_i r_i (the two reflections depend on
    x and t only, so all steps are formed at once and chained by a prefix product)."""
    H1 = _reflections(x[1:] - x[:-1])
    t_reflected = np.einsum("iab,ib->ia", H1, t[:-1])
    steps = _reflections(t[1:] - t_reflected) @ H1  # (m, 3, 3) rotations
    carried = _prefix_products(steps)                # carried[i] = steps[i] ... steps[0]
    r0 = _any_normal(t[0])
    r = np.concatenate([r0[None], np.einsum("iab,b->ia", carried, r0)])
    r -= np.sum(r * t, axis=1)[:, None] * t  # rounding only: keep r exactly normal to t
    return r / np.linalg.norm(r, axis=1)[:, None]


def _reflections(v):
    """(m, 3, 3) Householder reflections I - 2 v vᵀ / vᵀv (identity where v = 0)."""
    c = np.sum(v * v, axis=1)
    safe = np.where(c > 0, c, 1.0)
    H = np.eye(3)[None] - (2.0 / safe)[:, None, None] * np.einsum("ia,ib->iab", v, v)
    H[c == 0] = np.eye(3)
    return H


def _prefix_products(A):
    """P[i] = A[i] @ A[i-1] @ ... @ A[0] (Hillis-Steele scan, log2(m) batched products)."""
    P = A.copy()
    d = 1
    while d < len(P):
        P[d:] = P[d:] @ P[:-d]
        d *= 2
    return P


def _any_normal(t):
    helper = np.eye(3)[int(np.argmin(np.abs(t)))]
    n = np.cross(t, helper)
    return n / np.linalg.norm(n)


def _untwisted(x, t, r):
    """Spread the closing twist of a periodic curve's frames over its arc length."""
    phi = np.arctan2(np.cross(r[0], r[-1]) @ t[0], r[0] @ r[-1])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    angle = -phi * s / s[-1]
    b = np.cross(t, r)
    return np.cos(angle)[:, None] * r + np.sin(angle)[:, None] * b
