# SPDX-License-Identifier: GPL-3.0-or-later
"""Dense samples of a D-NURBS curve and the tests made on them: planarity and
self-intersection of the sampled polygon.

Samples: ``per_span`` parameters in every non-empty knot span (the spans are
where the curve can turn), the domain's end included for open curves only.
"""

import numpy as np

PER_SPAN = 24


def sample_parameters(curve, per_span=PER_SPAN):
    """(k,) ascending parameters over the curve's domain."""
    params = []
    for a, b in curve.spans(0):
        params.append(a + (b - a) * np.arange(per_span) / per_span)
    if not curve.periodic:
        params.append([curve.domain(0)[1]])
    return np.concatenate(params)


def sample_points(curve, params):
    """(k, 3) points of ``curve`` at ``params``."""
    return np.array([curve.evaluate(u) for u in params])


def sample_derivatives(curve, params):
    """(k, 3, 3): value, first and second derivative at each parameter."""
    return np.array([curve.derivatives(u, order=2) for u in params])


def plane_fit(points):
    """(centroid (3,), unit normal (3,), largest distance from the plane)."""
    centroid = points.mean(axis=0)
    _, singular, vt = np.linalg.svd(points - centroid)
    normal = vt[2]
    return centroid, normal, float(np.max(np.abs((points - centroid) @ normal)))


def first_crossing(points2d, closed):
    """Indices (i, j) of the first pair of non-adjacent polygon edges that cross
    properly, or None. ``points2d`` (k, 2); a closed polygon also joins the last
    point to the first."""
    a = points2d if closed else points2d[:-1]
    b = np.roll(points2d, -1, axis=0) if closed else points2d[1:]
    m = len(a)
    if m < 4:
        return None
    d = b - a  # (m, 2)

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    # o1, o2: ends of edge j against edge i; o3, o4: ends of edge i against edge j.
    o1 = cross(d[:, None, :], a[None, :, :] - a[:, None, :])
    o2 = cross(d[:, None, :], b[None, :, :] - a[:, None, :])
    o3 = cross(d[None, :, :], a[:, None, :] - a[None, :, :])
    o4 = cross(d[None, :, :], b[:, None, :] - a[None, :, :])
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)
    i, j = np.triu_indices(m, 2)
    pairs = hit[i, j]
    if closed:
        pairs &= ~((i == 0) & (j == m - 1))
    found = np.nonzero(pairs)[0]
    if found.size == 0:
        return None
    return int(i[found[0]]), int(j[found[0]])
