# SPDX-License-Identifier: GPL-3.0-or-later
"""Vectorized B-spline basis functions (Cox-de Boor, The NURBS Book A2.1/A2.2).

The solver evaluates one parameter per call; mapping a shape through the
deformation needs 10^4-10^6 points at once, hence this numpy version. Knot
vectors are flat and clamped or not (``n + degree + 1`` values), the domain is
``[t[degree], t[n]]``; parameters outside it are clamped onto it.
"""

import numpy as np


def local_basis(knots, degree, x):
    """Non-zero basis values at the parameters ``x`` (m,).

    Returns ``first`` (m,) int, the index of the first non-zero function, and
    ``values`` (m, degree + 1): ``B[first + a](x) = values[:, a]``.
    """
    t = np.asarray(knots, dtype=float)
    p = int(degree)
    n = t.size - p - 1
    x = np.clip(np.asarray(x, dtype=float), t[p], t[n])
    # span i with t[i] <= x < t[i+1], the last non-empty span closing the domain
    span = np.searchsorted(t, x, side="right") - 1
    span = np.clip(span, p, n - 1)
    while True:  # empty spans at the right end (repeated end knots)
        empty = t[span] == t[span + 1]
        if not empty.any():
            break
        span = np.where(empty, span - 1, span)
    values = np.ones((x.size, p + 1))
    left = np.zeros((x.size, p + 1))
    right = np.zeros((x.size, p + 1))
    for j in range(1, p + 1):
        left[:, j] = x - t[span + 1 - j]
        right[:, j] = t[span + j] - x
        saved = np.zeros(x.size)
        for r in range(j):
            denom = right[:, r + 1] + left[:, j - r]
            temp = np.divide(values[:, r], denom, out=np.zeros(x.size), where=denom != 0)
            new = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
            values[:, r] = new
        values[:, j] = saved
    return span - p, values


def basis_matrix(knots, degree, x):
    """Dense (m, n) matrix of every basis function at the parameters ``x`` (m,)."""
    first, values = local_basis(knots, degree, x)
    n = len(knots) - degree - 1
    B = np.zeros((first.size, n))
    rows = np.arange(first.size)[:, None]
    B[rows, first[:, None] + np.arange(degree + 1)[None, :]] = values
    return B


def clamped_knots(breaks, degree):
    """Flat clamped knot vector on the increasing break points ``breaks``."""
    b = list(breaks)
    return np.array([b[0]] * degree + b + [b[-1]] * degree, dtype=float)


def greville(knots, degree, count):
    """Greville abscissae (count,): the parameters at which the poles of an
    affine function sit (linear precision)."""
    t = np.asarray(knots, dtype=float)
    return np.array([t[i + 1:i + degree + 1].mean() for i in range(count)])


def tensor_grid(Bu, P, Bv):
    """Bu P Bvᵀ per coordinate: Bu (mu, nu), P (nu, nv, c), Bv (mv, nv) -> (mu, mv, c)."""
    nu, nv, c = P.shape
    half = (Bu @ P.reshape(nu, nv * c)).reshape(-1, nv, c)
    return np.einsum("anc,bn->abc", half, Bv, optimize=True)
