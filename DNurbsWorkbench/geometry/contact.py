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
goes through this one system; no analytic shortcut is needed for accuracy (Newton
converges to round-off), only for the first guess.

Between any two elementary (plane, cylinder, cone, sphere, torus) or B-spline
surfaces the same system runs in C++ with the same damped Newton rules
(solver_cpp/src/ball_contact.cpp) on the surfaces' closed forms or the core's
B-spline evaluator (OrientedSurface.native): each Python evaluation costs a dozen
FreeCAD calls, and a rounding solves the system hundreds of times.  Both paths take
the same steps and agree to round-off.  Outside a B-spline's knot range both
evaluate the end spans continued (OpenCASCADE's getDN does, and so does the core),
so a Newton step that leaves the parameter box sees the same surface on both.
"""

import math
from dataclasses import dataclass

import numpy as np

from .. import solver
from .newton import NewtonFailure, damped_newton
from .vec3 import vec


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
    offset = side * radius
    p1, n1, c1, c1u, c1v = s1.offset_frame(x[0], x[1], offset)
    p2, n2, c2, c2u, c2v = s2.offset_frame(x[2], x[3], offset)
    # the residual and Jacobian are filled from floats in one array each: per-vector
    # numpy arrays cost about a microsecond apiece, this system is solved thousands
    # of times per rounding
    ax, ay, az = float(axis[0]), float(axis[1]), float(axis[2])
    d = c1 - c2
    residual = np.array((d.x, d.y, d.z, (c1.x - origin[0]) * ax + (c1.y - origin[1]) * ay
                         + (c1.z - origin[2]) * az))
    jac = np.array(((c1u.x, c1v.x, -c2u.x, -c2v.x),
                    (c1u.y, c1v.y, -c2u.y, -c2v.y),
                    (c1u.z, c1v.z, -c2u.z, -c2v.z),
                    (c1u.x * ax + c1u.y * ay + c1u.z * az,
                     c1v.x * ax + c1v.y * ay + c1v.z * az, 0.0, 0.0)))
    return residual, jac, (p1, n1, c1, p2, n2)


def _failure(reason, residual):
    """The exception for a Newton failure ``reason`` (newton.py's reasons)."""
    if reason == "degenerate":
        # where the Python path's first evaluation raises (a pole or an apex)
        return ArithmeticError("degenerate surface point")
    return ContactFailure({"singular": "singular contact system",
                           "left": "contact iteration left the surfaces"}.get(
        reason, "contact iteration did not converge (residual %.3g mm)" % residual))


def _check_finite(radius, origin, axis, guess):
    """ValueError for NaN or infinite input (the C++ path checks the same itself)."""
    if not (math.isfinite(radius) and radius > 0):
        raise ValueError("solve_ball: radius must be finite and > 0")
    if not (np.all(np.isfinite(origin)) and np.all(np.isfinite(axis))):
        raise ValueError("solve_ball: origin and axis must be finite")
    if not np.all(np.isfinite(guess)):
        raise ValueError("solve_ball: guess contains NaN or infinite values")


def _solve_native(a1, a2, radius, side, origin, axis, guess, tol, max_iter):
    status, x, residual, points = solver._core().solve_ball(
        a1, a2, radius, side, origin, axis, guess, tol * max(1.0, radius), max_iter)
    if status != "converged":
        raise _failure(status, residual) from None
    center, p1, n1, p2, n2 = points
    return BallContact(center, p1, x[:2].copy(), n1, p2, x[2:].copy(), n2), x


def solve_ball(s1, s2, radius, side, origin, axis, guess, tol=1e-12, max_iter=40):
    """Ball of ``radius`` touching ``s1`` and ``s2`` with its centre in a plane.

    s1, s2 : OrientedSurface.
    side : +1 convex edge, -1 concave edge.
    origin, axis : (3,) a point of the plane and its unit normal.
    guess : (4,) initial (u1, v1, u2, v2).
    tol : residual tolerance relative to max(1, radius) (mm).
    Returns (BallContact, x (4,)); raises ContactFailure, ValueError for NaN or
    infinite input.  Two surfaces with a C++ evaluator (elementary or B-spline, any
    mix) go to the C++ solver.
    """
    a1, a2 = s1.native, s2.native
    if a1 is not None and a2 is not None:
        return _solve_native(a1, a2, float(radius), float(side), origin, axis, guess, tol,
                             max_iter)
    return solve_ball_python(s1, s2, radius, side, origin, axis, guess, tol, max_iter)


def solve_ball_python(s1, s2, radius, side, origin, axis, guess, tol=1e-12, max_iter=40):
    """``solve_ball`` on FreeCAD's evaluation of any surface (the reference the C++
    path is tested against)."""
    _check_finite(radius, origin, axis, guess)

    def system(x):
        return _residual_and_jacobian(s1, s2, radius, side, origin, axis, x)

    try:
        x, (p1, n1, c1, p2, n2) = damped_newton(system, guess, tol * max(1.0, radius), max_iter)
    except NewtonFailure as exc:
        raise _failure(exc.reason, exc.residual) from None
    return BallContact(vec(c1), vec(p1), x[:2].copy(), vec(n1), vec(p2), x[2:].copy(),
                       vec(n2)), x
