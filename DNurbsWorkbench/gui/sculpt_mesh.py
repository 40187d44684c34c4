# SPDX-License-Identifier: GPL-3.0-or-later
"""Sampling a D-NURBS surface on a fixed (u, v) grid, fast enough to redraw every frame.

While sculpting only the control points and weights move; the knots do not. The
basis functions at the grid's parameters are therefore computed once, per
direction (the surface is a tensor product, eq. 6), and every frame the grid
points and normals follow from small dense products with the homogeneous
control net (A = sum w p B, W = sum w B, s = A / W; derivatives by the quotient
rule), a few hundred microseconds for a 20 x 20 net sampled 52 x 52.

The basis values come from the solver itself (the Jacobian of a unit-weight
curve with the surface's knots along one direction is the B-spline basis), so
periodic directions follow the solver's own knot convention.
"""

import numpy as np

#: Samples per direction the grid aims at, at least MIN_PER_SPAN per knot span and
#: at most MAX_SAMPLES: a few thousand vertices for any net, smooth enough with
#: exact normals, and cheap to update (52 x 52 for a 20 x 20 net: a third less time
#: per frame than 69 x 69; drawing time is set by the pixels, not these vertices).
TARGET_SAMPLES = 48
MIN_PER_SPAN = 3
MAX_SAMPLES = 120


class SurfaceGrid:
    """A (su, sv) grid of parameters over a surface and its basis matrices.

    Arrays, all numpy float:
      u (su,), v (sv,)          grid parameters
      Bu (su, nu), dBu (su, nu) B-spline basis along u and its derivative
      Bv (sv, nv), dBv (sv, nv) the same along v
    """

    def __init__(self, surface, solver, target=TARGET_SAMPLES, max_samples=MAX_SAMPLES):
        self.counts = surface.counts
        self.u, self.Bu, self.dBu = _direction(surface, solver, 0, target, max_samples)
        self.v, self.Bv, self.dBv = _direction(surface, solver, 1, target, max_samples)

    @property
    def shape(self):
        return (self.u.size, self.v.size)

    def points_and_normals(self, p):
        """Grid points and unit normals of the surface with coordinates ``p``.

        p: flat [x, y, z, w] per control point (solver order, v fastest), (4 nu nv,).
        Returns (points (su sv, 3), normals (su sv, 3)), rows in grid order (v fastest).
        """
        nu, nv = self.counts
        P = np.asarray(p, dtype=float).reshape(nu, nv, 4)
        H = np.empty((4, nu, nv))  # homogeneous net (w x, w y, w z, w), one matrix each
        H[:3] = np.moveaxis(P[..., :3] * P[..., 3:4], -1, 0)
        H[3] = P[..., 3]
        # (su, nu) @ (4, nu, nv) @ (nv, sv) -> (4, su, sv), as BLAS products.
        rows, drows = self.Bu @ H, self.dBu @ H
        A, Au, Av = rows @ self.Bv.T, drows @ self.Bv.T, rows @ self.dBv.T
        W = A[3]
        s = A[:3] / W
        su = (Au[:3] - s * Au[3]) / W
        sv = (Av[:3] - s * Av[3]) / W
        n = np.cross(su, sv, axis=0).reshape(3, -1).T
        length = np.linalg.norm(n, axis=1, keepdims=True)
        # Degenerate points (collapsed rows, cusps) have no normal: any unit vector will do.
        n = np.where(length > 1e-300, n / np.maximum(length, 1e-300), np.array([0.0, 0.0, 1.0]))
        return np.ascontiguousarray(s.reshape(3, -1).T), n

    def parameters_of(self, index):
        """(u, v) of grid vertex ``index`` (row-major, v fastest)."""
        i, j = divmod(int(index), self.v.size)
        return float(self.u[i]), float(self.v[j])


def _direction(surface, solver, d, target, max_samples):
    """(params, B, dB) along direction d: the spans' ends and interior samples."""
    spans = surface.spans(d)
    per_span = max(MIN_PER_SPAN, -(-target // len(spans)))
    per_span = max(1, min(per_span, (max_samples - 1) // len(spans)))
    params = [spans[0][0]]
    for a, b in spans:
        params.extend(a + (b - a) * k / per_span for k in range(1, per_span + 1))
    params = np.array(params)
    knots = surface.knots_u if d == 0 else surface.knots_v
    degree = surface.degree_u if d == 0 else surface.degree_v
    periodic = surface.periodic_u if d == 0 else surface.periodic_v
    count = surface.counts[d]
    # A unit-weight curve with this direction's basis: ds/dx_i is N_i (eqs. 4-5).
    curve = solver.Curve(np.zeros((count, 3)), np.ones(count), knots, degree, periodic)
    B = np.empty((params.size, count))
    dB = np.empty((params.size, count))
    for k, t in enumerate(params):
        B[k] = curve.jacobian(t, term=0)[0, 0::4]
        dB[k] = curve.jacobian(t, term=1)[0, 0::4]
    return params, B, dB


def nearest_vertex(points, point):
    """Index of the row of ``points`` (k, 3) nearest ``point`` (3,)."""
    return int(np.argmin(np.sum((points - np.asarray(point)) ** 2, axis=1)))


def intersect_ray(surface, origin, direction, start, iterations=20):
    """(u, v) where the ray origin + t direction meets ``surface``, by Newton's method on
    s(u, v) - origin - t direction = 0 from ``start`` (u, v); None when it does not
    converge inside the domain (grazing rays, a start on another fold).

    A pick on the drawn mesh is off the true surface by the mesh's chord error,
    along the ray; projecting it onto the surface along the normal would shift the
    material point sideways, visibly so on oblique views. The ray meets the exact
    surface under the cursor."""
    (u0, u1), (v0, v1) = surface.domain(0), surface.domain(1)
    o = np.asarray(origin, dtype=float)
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    u, v = start
    t = float((surface.evaluate(u, v) - o) @ d)
    scale = max(1.0, float(np.abs(o).max()), abs(t))
    for _ in range(iterations):
        D = surface.derivatives(u, v, order=1)
        F = D[0] - o - t * d
        if np.linalg.norm(F) < 1e-10 * scale:
            return float(u), float(v)
        J = np.column_stack([D[1], D[2], -d])
        try:
            step = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return None
        u = _into(u + step[0], u0, u1, surface.periodic_u)
        v = _into(v + step[1], v0, v1, surface.periodic_v)
        t += step[2]
    return None


def _into(x, a, b, periodic):
    if periodic:
        return a + (x - a) % (b - a)
    return min(max(x, a), b)
