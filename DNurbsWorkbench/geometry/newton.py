# SPDX-License-Identifier: GPL-3.0-or-later
"""Damped Newton's method for the small square systems of the rounding (ball
contacts, corner balls): full steps, halved until the residual decreases."""

import numpy as np

from .vec3 import norm


class NewtonFailure(ArithmeticError):
    """``reason``: "singular", "left" (left the surfaces) or "stalled"; ``residual``."""

    def __init__(self, reason, residual):
        super().__init__("%s (residual %.3g)" % (reason, residual))
        self.reason, self.residual = reason, residual


def damped_newton(system, x, tol, max_iter=40):
    """Solve system(x) = 0; ``system(x)`` -> (residual (n,), jacobian (n, n), extra).

    Returns (x, extra) once |residual| <= tol.  Raises NewtonFailure.
    """
    x = np.array(x, dtype=float)
    residual, jac, extra = system(x)
    size = norm(residual)
    for _ in range(max_iter):
        if size <= tol:
            return x, extra
        try:
            step = np.linalg.solve(jac, -residual)
        except np.linalg.LinAlgError:
            raise NewtonFailure("singular", size) from None
        lam = 1.0
        while True:
            trial = x + lam * step
            try:
                r_t, j_t, e_t = system(trial)
                n_t = norm(r_t)
            except ArithmeticError:
                n_t = np.inf
            if n_t < size or lam < 1e-3:
                break
            lam *= 0.5
        if not np.isfinite(n_t):
            raise NewtonFailure("left", size)
        x, residual, jac, extra, size = trial, r_t, j_t, e_t, n_t
    raise NewtonFailure("stalled", size)
