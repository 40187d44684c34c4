# SPDX-License-Identifier: GPL-3.0-or-later
"""Polynomials on [0, 1] in Bernstein form: the exact algebra of corner patches.

A polynomial of degree d is its (d + 1, ...) array of Bernstein coefficients
(scalars (d + 1,), curves (d + 1, 3)).  Products, degree elevation and
derivatives are exact, so boundary data built from them (a blend's end section
times a reparametrization factor, corner_patch.py) lie exactly in the corner
patch's polynomial space.
"""

from functools import lru_cache
from math import comb

import numpy as np


@lru_cache(maxsize=None)
def elevation_matrix(d, n):
    """(n + 1, d + 1): Bernstein coefficients of degree d -> degree n >= d."""
    out = np.zeros((n + 1, d + 1))
    for k in range(n + 1):
        for j in range(max(0, k - (n - d)), min(d, k) + 1):
            out[k, j] = comb(d, j) * comb(n - d, k - j) / comb(n, k)
    return out


def elevate(c, n):
    """``c`` (d + 1, ...) raised to degree ``n``."""
    c = np.asarray(c, dtype=float)
    d = c.shape[0] - 1
    if d == n:
        return c.copy()
    if d > n:
        raise ValueError("cannot lower the degree from %d to %d" % (d, n))
    return np.tensordot(elevation_matrix(d, n), c, axes=(1, 0))


@lru_cache(maxsize=None)
def _product_weights(p, q):
    """(p + 1, q + 1) weights C(p, i) C(q, j) / C(p + q, i + j)."""
    return np.array([[comb(p, i) * comb(q, j) / comb(p + q, i + j) for j in range(q + 1)]
                     for i in range(p + 1)])


def multiply(a, b):
    """Product of a scalar polynomial ``a`` (p + 1,) and ``b`` (q + 1, ...)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    p, q = a.shape[0] - 1, b.shape[0] - 1
    w = _product_weights(p, q) * a[:, None]
    out = np.zeros((p + q + 1,) + b.shape[1:])
    for i in range(p + 1):
        out[i:i + q + 1] += w[i].reshape((-1,) + (1,) * (b.ndim - 1)) * b
    return out


def add(*terms):
    """Sum of polynomials of possibly different degrees (at the highest one)."""
    d = max(t.shape[0] for t in terms) - 1
    return sum(elevate(t, d) for t in terms)


def derivative(c):
    """d/dx of ``c`` (degree d -> d - 1)."""
    c = np.asarray(c, dtype=float)
    d = c.shape[0] - 1
    if d == 0:
        return np.zeros_like(c)
    return d * (c[1:] - c[:-1])


def basis(d, x):
    """(len(x), d + 1) Bernstein basis of degree d at the points ``x``."""
    x = np.atleast_1d(np.asarray(x, dtype=float))[:, None]
    i = np.arange(d + 1)[None, :]
    binom = np.array([comb(d, k) for k in range(d + 1)], dtype=float)[None, :]
    return binom * x ** i * (1.0 - x) ** (d - i)


def evaluate(c, x):
    """Values of ``c`` at ``x`` (len(x), ...)."""
    c = np.asarray(c, dtype=float)
    return np.tensordot(basis(c.shape[0] - 1, x), c, axes=(1, 0))


@lru_cache(maxsize=None)
def _fit_inverse(d):
    return np.linalg.inv(basis(d, np.linspace(0.0, 1.0, d + 1)))


def fit(values, d):
    """Bernstein coefficients (d + 1, ...) of the degree-d polynomial through
    ``values`` (d + 1, ...) at the equally spaced points linspace(0, 1, d + 1);
    exact when the data come from such a polynomial."""
    return np.tensordot(_fit_inverse(d), np.asarray(values, dtype=float), axes=(1, 0))


def fit_points(d):
    """The points ``fit`` expects its values at."""
    return np.linspace(0.0, 1.0, d + 1)
