# SPDX-License-Identifier: GPL-3.0-or-later
"""Correspondences between data points and material points (compiled core).

`closest_points` finds, for each data point d (n, 3), the parameters (u, v)
of the nearest material point of a surface: the nearest of a grid of surface
samples (CGAL kd-tree) starts a bounded Newton iteration on ½|s(u, v) - d|²
(solver_cpp/src/spatial.cpp). `collocation` is the sparse matrix B (n, ncp)
of rational basis values with s(u_i, v_i) = Σ_j B_ij P_j at frozen weights.
"""

import numpy as np

from .. import solver


def _core():
    return solver._core()


def closest_points(model, points, previous=None, threads=1):
    """dict: params (n, 2), foot (n, 3), distance (n,), iterations (n,), not_converged."""
    prev = None if previous is None else np.ascontiguousarray(previous, dtype=float)
    return _core().closest_points(model._m, np.ascontiguousarray(points, dtype=float), prev,
                                  threads=int(threads))


def surface_points(model, params):
    """s(u_i, v_i) as an (n, 3) array."""
    pts, _cp, _R = _core().surface_points(model._m, np.ascontiguousarray(params, dtype=float))
    return pts


def collocation(model, params):
    """(points (n, 3), B scipy.sparse.csr (n, ncp)) at params (n, 2)."""
    pts, cp, R = _core().surface_points(model._m, np.ascontiguousarray(params, dtype=float))
    return pts, collocation_matrix(cp, R, model.ncp)


def collocation_matrix(cp, R, ncp):
    """B scipy.sparse.csr (n, ncp) from collocation rows cp, R (n, nloc)."""
    import scipy.sparse as sp
    n, nloc = cp.shape
    return sp.csr_matrix((R.ravel(), cp.ravel(), np.arange(0, n * nloc + 1, nloc)), shape=(n, ncp))


def surface_points_basis(model, params):
    """(cp (n, nloc) control point indices, R (n, nloc) rational basis values) at params (n, 2)."""
    _pts, cp, R = _core().surface_points(model._m, np.ascontiguousarray(params, dtype=float))
    return cp, R


def project_from(model, points, start, iterations=30, threads=1):
    """Bounded Newton projection from start (n, 2); iterations=0 evaluates there.

    Same dict as closest_points."""
    return _core().project_points(model._m, np.ascontiguousarray(points, dtype=float),
                                  np.ascontiguousarray(start, dtype=float), max_iterations=int(iterations),
                                  threads=int(threads))


def cell_sums(cp, R, a, b, v, Qy, ncp, threads=1):
    """Per knot-span cell sums of the Gauss-Newton step (compiled):
    (cell control points (ncell, nloc), Σ (R_i R_iᵀ) ⊗ Q_i (ncell, 3 nloc, 3 nloc),
    Σ R_i ⊗ Qy_i (ncell, 3 nloc)) with Q_i = a_i I + b_i v_i v_iᵀ, unknowns 3 l + x.

    cp, R (n, nloc) collocation rows; a, b (n,); v, Qy (n, 3); threads: cells in parallel."""
    f = np.ascontiguousarray
    cells, blocks, rhs = _core().cell_sums(f(cp, dtype=np.int32), f(R, dtype=float),
                                           f(a, dtype=float), f(b, dtype=float), f(v, dtype=float),
                                           f(Qy, dtype=float), int(ncp), threads=int(threads))
    m = 3 * cells.shape[1]
    return cells, blocks.reshape(-1, m, m), rhs
