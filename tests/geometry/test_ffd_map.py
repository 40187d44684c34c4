# SPDX-License-Identifier: GPL-3.0-or-later
"""The lattice and the vectorized deformation map of geometry/ffd.py
(_ffd_lattice, _ffd_map, _ffd_basis) against the solver's point-by-point volume."""

import unittest

import FreeCAD  # noqa: F401  (Part, imported by the geometry package, needs it first)
import numpy as np

import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry._ffd_basis import basis_matrix, local_basis
from DNurbsWorkbench.geometry._ffd_lattice import FACES, Lattice
from DNurbsWorkbench.geometry._ffd_map import DeformationMap


class LatticeTest(unittest.TestCase):

    def test_rest_volume_is_the_identity_and_params_its_inverse(self):
        lat = Lattice([-3.0, 1.0, 2.0], [7.0, 4.0, 2.5], (5, 4, 3), (3, 2, 1), held=("ymin",))
        vol = lat.volume(S)
        rng = np.random.RandomState(1)
        lo, hi = lat.box
        for x in lo + rng.rand(30, 3) * (hi - lo):
            np.testing.assert_allclose(vol.evaluate(*lat.params(x)[0]), x, atol=1e-12 * lat.length)

    def test_padding_spares_the_held_sides(self):
        lat = Lattice([0, 0, 0], [10, 8, 6], (4, 4, 4), (2, 2, 2), held=("zmin", "xmax"))
        lo, hi = lat.box
        np.testing.assert_allclose(lo, [-0.5, -0.5, 0.0])
        np.testing.assert_allclose(hi, [10.0, 8.5, 6.5])
        self.assertEqual(lat.length, 10.5)

    def test_face_indices_are_the_boundary_layers(self):
        lat = Lattice([0, 0, 0], [1, 1, 1], (3, 4, 5), (2, 2, 2))
        P = lat.p0.reshape(-1, 3)
        lo, hi = lat.box
        for name in FACES:
            d, side = divmod(FACES.index(name), 2)
            idx = lat.face_indices(name)
            self.assertEqual(idx.size, np.prod(lat.counts) // lat.counts[d])
            np.testing.assert_allclose(P[idx, d], (lo if side == 0 else hi)[d])


class MapTest(unittest.TestCase):

    def test_map_equals_the_deformed_volume(self):
        rng = np.random.RandomState(4)
        for degrees in ((1, 2, 3), (3, 3, 3), (2, 1, 2)):
            lat = Lattice([0, 0, 0], [4, 3, 2], (4, 4, 5), degrees)
            d = 0.3 * rng.randn(*lat.counts, 3)
            fmap = DeformationMap(lat, d)
            vol = S.Volume(lat.p0 + d, np.ones(lat.counts), *lat.knots, *lat.degrees)
            lo, hi = lat.box
            X = lo + rng.rand(500, 3) * (hi - lo)
            ref = np.array([vol.evaluate(*u) for u in lat.params(X)])
            np.testing.assert_allclose(fmap(X), ref, atol=1e-12 * lat.length, err_msg=str(degrees))

    def test_affine_displacements_are_recognized(self):
        lat = Lattice([0, 0, 0], [4, 3, 2], (4, 4, 4), (2, 2, 2))
        A = np.array([[1.1, 0.2, 0.0], [0.0, 0.9, 0.1], [0.05, 0.0, 1.0]])
        b = np.array([1.0, -2.0, 0.5])
        P0 = lat.p0.reshape(-1, 3)
        fmap = DeformationMap(lat, (P0 @ A.T + b - P0).reshape(lat.p0.shape))
        got_A, got_b = fmap.affine()
        np.testing.assert_allclose(got_A, A, atol=1e-12)
        np.testing.assert_allclose(got_b, b, atol=1e-12)
        X = np.random.RandomState(0).rand(20, 3) * [4, 3, 2]
        np.testing.assert_allclose(fmap(X), X @ A.T + b, atol=1e-12)
        bent = fmap.d.copy()
        bent[1, 1, 1, 2] += 1e-6
        self.assertIsNone(DeformationMap(lat, bent).affine())


class BasisTest(unittest.TestCase):

    def test_partition_of_unity_and_clamped_ends(self):
        knots = np.array([0, 0, 0, 0, 0.2, 0.5, 0.5, 0.9, 1, 1, 1, 1.0])
        x = np.concatenate([np.linspace(0, 1, 101), [0.5, 0.2, 1.0]])
        B = basis_matrix(knots, 3, x)
        np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=1e-15)
        self.assertEqual(B[0, 0], 1.0)
        self.assertEqual(B[-1, -1], 1.0)
        first, values = local_basis(knots, 3, np.array([0.5]))
        self.assertEqual(values.shape, (1, 4))
        np.testing.assert_allclose(B[101, first[0]:first[0] + 4], values[0])


if __name__ == "__main__":
    unittest.main()
