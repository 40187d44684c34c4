# SPDX-License-Identifier: GPL-3.0-or-later
"""Contact points of a rolling ball with two surfaces.

The centre of a ball of radius r touching both surfaces lies on both offset
surfaces  S_i - side * r * n_i  (n_i outward normals; side = +1 for a convex edge,
where the ball sits inside the material, -1 for a concave one).  The spine, the
intersection of the two offsets, is traced one cross-section plane at a time:
for a plane through ``origin`` with normal ``axis`` we solve, by Newton's method
on (u1, v1, u2, v2),

    S1(u1, v1) - side r n1(u1, v1) = S2(u2, v2) - side r n2(u2, v2)     (3 equations)
    (S1(u1, v1) - side r n1(u1, v1) - origin) . axis = 0              (1 equation)

The foot points S1(u1, v1), S2(u2, v2) are the contact points: projecting the
spine back onto each surface along its normal.  Every surface type Part offers
goes through this one path; no analytic shortcut is needed for accuracy (Newton
converges to round-off), only for the first guess.
"""

from dataclasses import dataclass

import numpy as np

from .vec3 import norm


@dataclass
class BallContact:
    """The ball in one cross-section plane.  Vectors are (3,) arrays, uv (2,)."""
    center: np.ndarray
    p1: np.ndarray
    uv1: np.ndarray
    n1: np.ndarray
    p2: np.ndarray
    uv2: np.ndarray
    n2: np.ndarray


class ContactFailure(ArithmeticError):
    """Newton's method found no ball touching both surfaces in this plane."""


def _residual_and_jacobian(s1, s2, radius, side, origin, axis, x):
    p1, n1, (s1u, s1v), (n1u, n1v) = s1.frame(x[0], x[1])
    p2, n2, (s2u, s2v), (n2u, n2v) = s2.frame(x[2], x[3])
    c1 = p1 - side * radius * n1
    c2 = p2 - side * radius * n2
    residual = np.empty(4)
    residual[:3] = c1 - c2
    residual[3] = (c1 - origin).dot(axis)
    jac = np.zeros((4, 4))
    jac[:3, 0] = s1u - side * radius * n1u
    jac[:3, 1] = s1v - side * radius * n1v
    jac[:3, 2] = -(s2u - side * radius * n2u)
    jac[:3, 3] = -(s2v - side * radius * n2v)
    jac[3, 0] = jac[:3, 0].dot(axis)
    jac[3, 1] = jac[:3, 1].dot(axis)
    return residual, jac, (p1, n1, c1, p2, n2)


def solve_ball(s1, s2, radius, side, origin, axis, guess, tol=1e-12, max_iter=40):
    """Ball of ``radius`` touching ``s1`` and ``s2`` with its centre in a plane.

    s1, s2 : OrientedSurface.
    side : +1 convex edge, -1 concave edge.
    origin, axis : (3,) a point of the plane and its unit normal.
    guess : (4,) initial (u1, v1, u2, v2).
    tol : residual tolerance relative to max(1, radius) (mm).
    Returns (BallContact, x (4,)); raises ContactFailure.
    """
    x = np.array(guess, dtype=float)
    scale = max(1.0, radius)
    residual, jac, geo = _residual_and_jacobian(s1, s2, radius, side, origin, axis, x)
    size = norm(residual)
    for _ in range(max_iter):
        if size <= tol * scale:
            p1, n1, c1, p2, n2 = geo
            return BallContact(c1, p1, x[:2].copy(), n1, p2, x[2:].copy(), n2), x
        try:
            step = np.linalg.solve(jac, -residual)
        except np.linalg.LinAlgError:
            raise ContactFailure("singular contact system") from None
        # halve the step until the residual decreases (guards the first iterations)
        lam = 1.0
        while True:
            trial = x + lam * step
            try:
                r_t, j_t, g_t = _residual_and_jacobian(s1, s2, radius, side, origin, axis, trial)
                n_t = norm(r_t)
            except ArithmeticError:
                n_t = np.inf
            if n_t < size or lam < 1e-3:
                break
            lam *= 0.5
        if not np.isfinite(n_t):
            raise ContactFailure("contact iteration left the surfaces")
        x, residual, jac, geo, size = trial, r_t, j_t, g_t, n_t
    raise ContactFailure("contact iteration did not converge (residual %.3g mm)" % size)
