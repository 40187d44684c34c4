# SPDX-License-Identifier: GPL-3.0-or-later
"""Point sets for surface fitting: the paper's Fig. 3 cases and synthetic scans.

Used by the tests, bench/fit_vs_peers.py and demos. Every function returns an
(n, 3) float array (mm) and is deterministic (seeded).

Fig. 3 of the paper shows (a) 19 points on a hemisphere fitted by a 7x7
quadratic net, (b) 19 points on a convex/concave surface (7x7 quadratic),
(c) 25 points on a wave, fitted by a 5x5 quadratic net. The paper does not
list its points; these are our choice of the same kind.
"""

import numpy as np


def hemisphere_19(radius=10.0):
    """Pole, a ring of 6 at 45 degrees, a ring of 12 on the equator (z = 0)."""
    pts = [(0.0, 0.0, radius)]
    polar = np.pi / 4
    for k in range(6):
        a = 2 * np.pi * k / 6
        pts.append((radius * np.sin(polar) * np.cos(a), radius * np.sin(polar) * np.sin(a), radius * np.cos(polar)))
    for k in range(12):
        a = 2 * np.pi * (k + 0.5) / 12
        pts.append((radius * np.cos(a), radius * np.sin(a), 0.0))
    return np.array(pts)


def convex_concave(x, y, size=10.0):
    """z(x, y) of a sheet that bulges up on one side and down on the other."""
    u, v = x / size, y / size
    return 0.3 * size * np.sin(np.pi * u) * (1.0 - 0.25 * v * v)


def convex_concave_19(size=10.0):
    """19 scattered points of `convex_concave` over [-size, size]², fixed layout."""
    rng = np.random.default_rng(19)
    corners = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1], [0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]], float)
    xy = np.vstack([corners, rng.uniform(-0.9, 0.9, (10, 2))]) * size
    return np.column_stack([xy, convex_concave(xy[:, 0], xy[:, 1], size)])


def wave(x, y, size=10.0):
    """z(x, y) of a sinusoidal wave over [0, size]²."""
    return 0.15 * size * np.sin(2 * np.pi * x / size) * np.cos(np.pi * y / size)


def wave_25_grid(size=10.0):
    """The wave sampled on a 5x5 grid: (5, 5, 3), row-major in x then y."""
    g = np.linspace(0.0, size, 5)
    X, Y = np.meshgrid(g, g, indexing="ij")
    return np.stack([X, Y, wave(X, Y, size)], axis=-1)


def scan_surface(x, y, size=100.0):
    """z(x, y) of the synthetic scanned part (a smooth hump and saddle)."""
    u, v = x / size, y / size
    return size * (0.12 * np.sin(2.2 * u) * np.cos(1.7 * v) + 0.05 * u * v)


def noisy_scan(n, noise=0.2, size=100.0, seed=7):
    """n points uniformly scattered over [-size, size]² on `scan_surface`, plus
    Gaussian noise of standard deviation `noise` (mm) in z."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-size, size, (n, 2))
    z = scan_surface(xy[:, 0], xy[:, 1], size) + rng.normal(0.0, noise, n)
    return np.column_stack([xy, z])
