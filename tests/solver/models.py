# SPDX-License-Identifier: GPL-3.0-or-later
"""Small test models and an independent reference evaluator.

The reference evaluator is a slow, obviously-correct Cox-de Boor recursion on
the extended knot vector: it shares no code with the C++ core.
"""
import numpy as np

import DNurbsWorkbench.solver as S


def open_knots(n, p, a=0.0, b=1.0, interior=None):
    inner = list(np.linspace(a, b, n - p + 1)[1:-1]) if interior is None else list(interior)
    return [a] * (p + 1) + inner + [b] * (p + 1)


def extended_knots(knots, p, n, periodic):
    """The full knot vector of the solver convention (docs/architecture.md)."""
    if not periodic:
        return list(knots)
    T = knots[n] - knots[0]
    ext = []
    for k in range(n + 2 * p + 1):
        j = k - p
        q, r = divmod(j, n)
        ext.append(knots[r] + q * T)
    return ext


def basis(i, p, t, u):
    """Cox-de Boor B_{i,p}(u) on knots t (half-open spans, last span closed)."""
    if p == 0:
        if t[i] <= u < t[i + 1]:
            return 1.0
        return 1.0 if (u == t[-1] and t[i] < u <= t[i + 1]) else 0.0
    a = 0.0 if t[i + p] == t[i] else (u - t[i]) / (t[i + p] - t[i]) * basis(i, p - 1, t, u)
    b = 0.0 if t[i + p + 1] == t[i + 1] else (t[i + p + 1] - u) / (t[i + p + 1] - t[i + 1]) * basis(i + 1, p - 1, t, u)
    return a + b


def reference_curve_point(poles, weights, knots, p, periodic, u):
    n = len(poles)
    t = extended_knots(knots, p, n, periodic)
    if periodic:
        a, T = knots[0], knots[n] - knots[0]
        u = a + ((u - a) % T)
        # Evaluate on the closed domain [t_p, t_{p+n}]; the right end closes the last span.
    nb = n + p if periodic else n
    num = np.zeros(3)
    den = 0.0
    for i in range(nb):
        b = basis(i, p, t[:] if not periodic else t, u) if not periodic else _periodic_basis(i, p, t, u, n)
        num += weights[i % n] * b * poles[i % n]
        den += weights[i % n] * b
    return num / den


def _periodic_basis(i, p, t, u, n):
    # The recursion on the extended vector, whose last used span ends at t[p+n].
    t = list(t)
    return basis(i, p, t[: n + p + p + 1], u)


def wavy_surface(nu=6, nv=5, pu=3, pv=2, rational=True, periodic_u=False, seed=3):
    rng = np.random.RandomState(seed)
    P = np.zeros((nu, nv, 3))
    for i in range(nu):
        for j in range(nv):
            if periodic_u:
                a = 2 * np.pi * i / nu
                P[i, j] = [(2 + 0.2 * j) * np.cos(a), (2 + 0.2 * j) * np.sin(a), j + 0.2 * np.sin(i + j)]
            else:
                P[i, j] = [i, j, 0.4 * np.sin(i + 0.7 * j)]
    P += 0.05 * rng.randn(nu, nv, 3)
    W = 0.6 + rng.rand(nu, nv) if rational else np.ones((nu, nv))
    ku = list(np.linspace(0, 1, nu + 1)) if periodic_u else open_knots(nu, pu, interior=np.sort(rng.rand(nu - pu - 1)))
    kv = open_knots(nv, pv)
    return S.Surface(P, W, ku, kv, pu, pv, periodic_u, False)


def wavy_curve(n=7, p=3, rational=True, periodic=False, seed=5):
    rng = np.random.RandomState(seed)
    P = rng.rand(n, 3) * 2
    W = 0.5 + rng.rand(n) if rational else np.ones(n)
    if periodic:
        k = list(np.cumsum(np.r_[0, 0.5 + rng.rand(n)]))
        k = [x / k[-1] for x in k]
    else:
        k = open_knots(n, p, interior=np.sort(rng.rand(n - p - 1)))
    return S.Curve(P, W, k, p, periodic)
