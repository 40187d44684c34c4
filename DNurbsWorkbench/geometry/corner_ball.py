# SPDX-License-Identifier: GPL-3.0-or-later
"""The ball of the rounding radius that touches all three faces at a vertex.

Where three rounded edges of the same kind (all convex or all concave) meet,
the rolling balls of the three edges become one ball touching the three faces:
its centre lies on all three offset surfaces S_i - side r n_i.  Each blend ends
at its section through that centre, so the three end sections meet pairwise at
the ball's contact points and leave a curvilinear triangle for the corner patch.

Newton's method on (u1, v1, u2, v2, u3, v3):

    c_1 - c_2 = 0,  c_1 - c_3 = 0,   c_i = S_i(u_i, v_i) - side r n_i(u_i, v_i).

On three surfaces with a C++ evaluator (elementary or B-spline, OrientedSurface.native)
the same steps run in C++ (solver_cpp/src/corner_ball.cpp),
as the edges' ball contacts do (contact.py).
"""

from dataclasses import dataclass

import numpy as np

from .. import solver
from .newton import NewtonFailure, damped_newton


@dataclass
class CornerBall:
    """centre (3,); points[i], uvs[i], normals[i]: contact with faces[i] ((3,), (2,), (3,))."""
    centre: np.ndarray
    points: list
    uvs: list
    normals: list
    radius: float
    side: float


def _offset_point(surface, radius, side, u, v):
    p, n, (su, sv), (nu, nv) = surface.frame(u, v)
    return p, n, p - side * radius * n, su - side * radius * nu, sv - side * radius * nv


def _failure(radius, residual):
    return ArithmeticError("no ball of radius %.4g mm touches the three faces (residual "
                           "%.2g mm)" % (radius, residual))


def corner_ball(surfaces, radius, side, guesses, tol=1e-12, max_iter=40):
    """CornerBall touching the three OrientedSurfaces ``surfaces``.

    side : +1 (convex corner, the ball inside the material) or -1 (concave).
    guesses : three (u, v) starting parameters (e.g. the edges' own contacts).
    Raises ArithmeticError when Newton's method does not converge, ValueError for
    NaN or infinite guesses.  Three surfaces with a C++ evaluator (elementary or
    B-spline) go to the C++ solver.
    """
    x = np.array([c for uv in guesses for c in uv], dtype=float)
    if not np.all(np.isfinite(x)):
        raise ValueError("corner_ball: guess contains NaN or infinite values")
    native = [s.native for s in surfaces]
    if all(a is not None for a in native):
        return _corner_ball_native(native, float(radius), float(side), x, tol, max_iter)
    return corner_ball_python(surfaces, radius, side, x, tol, max_iter)


def _corner_ball_native(native, radius, side, x, tol, max_iter):
    status, x, residual, points = solver._core().solve_corner_ball(
        *native, radius, side, x, tol * max(1.0, radius), max_iter)
    if status == "degenerate":
        raise ArithmeticError("degenerate surface point")   # as the Python frame raises
    if status != "converged":
        raise _failure(radius, residual)
    return CornerBall(points[0], list(points[1:4]), [x[2 * i:2 * i + 2].copy() for i in range(3)],
                      list(points[4:7]), radius, side)


def corner_ball_python(surfaces, radius, side, x, tol=1e-12, max_iter=40):
    """``corner_ball`` from x (6,) on FreeCAD's evaluation of any surface (the
    reference the C++ path is tested against)."""
    scale = max(1.0, radius)

    def system(x):
        data = [_offset_point(s, radius, side, x[2 * i], x[2 * i + 1])
                for i, s in enumerate(surfaces)]
        c = [d[2] for d in data]
        res = np.r_[c[0] - c[1], c[0] - c[2]]
        jac = np.zeros((6, 6))
        for i, d in enumerate(data):
            sign = 1.0 if i == 0 else -1.0
            rows = [slice(0, 3), slice(3, 6)] if i == 0 else [slice(3 * (i - 1), 3 * i)]
            for r in rows:
                jac[r, 2 * i] = sign * d[3]
                jac[r, 2 * i + 1] = sign * d[4]
        return res, jac, data

    try:
        x, data = damped_newton(system, x, tol * scale, max_iter)
    except NewtonFailure as exc:
        raise _failure(radius, exc.residual) from None
    return CornerBall(data[0][2].copy(), [d[0] for d in data],
                      [x[2 * i:2 * i + 2].copy() for i in range(3)],
                      [d[1] for d in data], float(radius), float(side))


def section_through(link, point, s_guess, tol=1e-12, max_iter=50):
    """Chain parameter s of ``link``'s section whose plane passes through ``point``.

    The section plane at s passes through e(t(s)) square to e'(t(s)); Newton on
    f(s) = (point - e) . e' / |e'| with f' estimated by a secant.
    """
    def f(s):
        origin, axis = link.spine.plane(link.t_of(s))
        return float((point - origin).dot(axis))

    s0, f0 = s_guess, f(s_guess)
    s1 = s0 + (1e-3 if f0 > 0 else -1e-3) * max(1.0, abs(f0))
    f1 = f(s1)
    for _ in range(max_iter):
        if abs(f1) <= tol * max(1.0, abs(s1)):
            return s1
        if f1 == f0:
            break
        s0, s1, f0 = s1, s1 - f1 * (s1 - s0) / (f1 - f0), f1
        f1 = f(s1)
    raise ArithmeticError("no section of %s passes through the corner ball's centre" % link.name)
