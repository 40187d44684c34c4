# SPDX-License-Identifier: GPL-3.0-or-later
"""The deformation map of a free-form deformation, x -> x + d(u(x)).

u(x) are the lattice coordinates of x in the undeformed volume (exact: the
rest volume is the identity map of its box) and d(u) = sum N_ijk(u) d_ijk the
B-spline of the pole displacements, so that the map is the deformed volume
V(u(x)) = V0(u(x)) + d(u(x)) = x + d(u(x)) without the round-off of
subtracting V0. Outside the volume (only the parts of surfaces beyond their
faces reach there) the displacement of the nearest boundary point is used.
"""

import numpy as np

from ._ffd_basis import local_basis


class DeformationMap:
    """``lattice``: the _ffd_lattice.Lattice; ``displacements`` (nu, nv, nw, 3)."""

    def __init__(self, lattice, displacements):
        self.lattice = lattice
        self.d = np.asarray(displacements, float)

    def displacement(self, points, chunk=20000):
        """d(u(x)) (k, 3) at world points (k, 3)."""
        points = np.asarray(points, float).reshape(-1, 3)
        out = np.empty_like(points)
        for start in range(0, points.shape[0], chunk):
            out[start:start + chunk] = self._displacement(points[start:start + chunk])
        return out

    def _displacement(self, points):
        lat = self.lattice
        u = lat.params(points)
        (fu, nu), (fv, nv), (fw, nw) = [local_basis(lat.knots[a], lat.degrees[a], u[:, a]) for a in range(3)]
        pu, pv, pw = lat.degrees
        _, cv, cw = lat.counts
        flat = self.d.reshape(-1, 3)
        out = np.zeros((points.shape[0], 3))
        for a in range(pu + 1):
            for b in range(pv + 1):
                row = ((fu + a) * cv + (fv + b)) * cw + fw  # flat index of pole (a, b, 0) of each point
                along_w = nw[:, :1] * flat[row]
                for c in range(1, pw + 1):
                    along_w += nw[:, c:c + 1] * flat[row + c]
                out += (nu[:, a] * nv[:, b])[:, None] * along_w
        return out

    def __call__(self, points):
        points = np.asarray(points, float).reshape(-1, 3)
        return points + self.displacement(points)

    def affine(self, tol=1e-12):
        """(A (3, 3), b (3,)) with map(x) = A x + b exactly when the pole
        displacements are an affine function of the rest poles (affine
        invariance of B-splines), within ``tol`` x the lattice size; else None."""
        P0 = self.lattice.p0.reshape(-1, 3)
        D = self.d.reshape(-1, 3)
        X = np.hstack([P0, np.ones((P0.shape[0], 1))])
        coef, *_ = np.linalg.lstsq(X, D, rcond=None)
        if np.abs(X @ coef - D).max() > tol * self.lattice.length:
            return None
        return np.eye(3) + coef[:3].T, coef[3]
