# SPDX-License-Identifier: GPL-3.0-or-later
"""The blends' interpolation along u: the collocation matrices against scipy's
design_matrix built independently here (periodic: folded by a sparse product), the
knot averages against numpy's mean, the interpolant through its samples, and the
sparse and dense solves against each other."""

import unittest

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import BSpline

from DNurbsWorkbench.geometry import spline_interp as si


def _reference_sparse(basis, params):
    """design_matrix, folded onto the independent poles for a periodic basis."""
    if basis.periodic:
        lo, hi = basis.domain
        params = lo + np.mod(params - lo, hi - lo)
    full = BSpline.design_matrix(params, basis.knots, basis.degree, extrapolate=True)
    if not basis.periodic:
        return full.tocsr()
    columns = np.arange(full.shape[1])
    fold = sp.csr_matrix((np.ones(columns.size), (columns, columns % basis.count)),
                         shape=(columns.size, basis.count))
    return (full @ fold).tocsr()


def _samples(rng, n):
    params = np.cumsum(rng.random(n) + 0.05)
    return params - params[0], float(params[-1] - params[0] + rng.random() + 0.05)


class SplineInterpTest(unittest.TestCase):
    def test_sparse_matrix_is_design_matrix(self):
        """Same entries, values and order (the sparse LU then factors the same matrix)."""
        rng = np.random.default_rng(1)
        for trial in range(60):
            params, period = _samples(rng, int(rng.integers(24, 160)))
            basis = si.interpolation_basis(params, 5, bool(trial % 2), period)
            got = basis.matrix(params, sparse=True).tocsc()
            want = _reference_sparse(basis, params).tocsc()
            np.testing.assert_array_equal(got.indptr, want.indptr)
            np.testing.assert_array_equal(got.indices, want.indices)
            np.testing.assert_array_equal(got.data, want.data)
            np.testing.assert_array_equal(basis.matrix(params), want.toarray())

    def test_knot_averages(self):
        rng = np.random.default_rng(2)
        for _ in range(200):
            n = int(rng.integers(6, 50))
            params = np.cumsum(rng.random(n) * 10 ** rng.uniform(-3, 3))
            knots = si.interpolation_basis(params, 5).knots
            want = [params[j:j + 5].mean() for j in range(1, n - 5)]
            np.testing.assert_array_equal(knots[6:-6], want)

    def test_interpolates(self):
        """The spline passes through its samples; dense and sparse solves agree."""
        rng = np.random.default_rng(3)
        for periodic in (False, True):
            for n in (8, 41, si.SPARSE_FROM + 20):
                params, period = _samples(rng, n)
                values = rng.standard_normal((n, 6, 3))
                basis = si.interpolation_basis(params, 5, periodic, period)
                poles = si.interpolate(basis, params, values)
                spline = BSpline(basis.knots, _full_poles(basis, poles), 5)
                np.testing.assert_allclose(spline(params), values, atol=1e-11)
                dense = np.linalg.solve(basis.matrix(params), values.reshape(n, -1))
                np.testing.assert_allclose(poles.reshape(basis.count, -1), dense, atol=1e-11)

    def test_too_few_samples(self):
        with self.assertRaises(ValueError):
            si.interpolation_basis([0.0, 1.0, 2.0], 5)
        with self.assertRaises(ValueError):
            si.interpolation_basis([0.0, 1.0, 2.0], 5, periodic=True, period=3.0)


def _full_poles(basis, poles):
    """The poles of every extended basis function (periodic: wrapped)."""
    columns = len(basis.knots) - basis.degree - 1
    return poles[np.arange(columns) % basis.count]


if __name__ == "__main__":
    unittest.main()
