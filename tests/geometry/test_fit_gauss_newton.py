# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/_fit_gauss_newton.py: the correspondence step's linear algebra.

References built here with dense numpy: the (n, 3, 3) spring matrices
Q_i = M_i + ε (I - M_i) from the tangents, and the step's normal equations
(K ⊗ I₃ + c Σ (B_i ⊗ I₃)ᵀ Q_i (B_i ⊗ I₃)) P = c Σ (B_i ⊗ I₃)ᵀ Q_i y_i
with the dense collocation matrix. The fast path (per-cell Gram products,
banded Cholesky or sparse LU, low-rank updates) must give the same poles.
"""

import unittest

import numpy as np

from DNurbsWorkbench.geometry import _fit_samples as samples
from DNurbsWorkbench.geometry._fit_frame import plane_sheet, thin_plate_material
from DNurbsWorkbench.geometry._fit_gauss_newton import (LOCAL_SLACK, NormalSystem, Tangents, apply_projector,
                                                          shape_settled)
from DNurbsWorkbench.geometry._fit_relax import scalar_stiffness
from DNurbsWorkbench.geometry._fit_spatial import closest_points, collocation_matrix


def projection_on_a_curved_sheet(n=500, net=(7, 6), degree=(3, 3), seed=3):
    """Data, K and the closest points of a sheet that is not flat (tangents
    not along the axes), with some points on its edges and corners."""
    data = samples.noisy_scan(n, noise=0.3, seed=seed)
    sheet = plane_sheet(data, net, degree)
    model = sheet.model.copy()
    p = model.p.reshape(-1, 4)
    p[:, 2] += 0.01 * p[:, 0] * p[:, 1] / 10.0  # a saddle: normals vary
    model.p = p.ravel()
    K = scalar_stiffness(model, thin_plate_material(sheet.lengths))
    proj = closest_points(model, data)
    return data, model, K, proj


def dense_projector(proj, bound):
    """M_i from its definition: I - J (JᵀJ)⁻¹ Jᵀ, J the tangents of the free parameters."""
    M = []
    for su, sv, flag in zip(proj["du"], proj["dv"], bound):
        J = np.column_stack([t for t, fixed in ((su, flag & 1), (sv, flag & 2)) if not fixed] or [np.zeros(3)])
        M.append(np.eye(3) - J @ np.linalg.pinv(J))
    return np.array(M)


class ProjectorTest(unittest.TestCase):
    def test_projectors_eliminate_the_free_tangents(self):
        data, model, K, proj = projection_on_a_curved_sheet()
        bound = proj["bound"].copy()
        bound[:40] = np.arange(40) % 4  # every kind: inside, u held, v held, corner
        alpha, beta, v = Tangents(proj).projectors(bound)
        ref = dense_projector(proj, bound)
        rng = np.random.default_rng(0)
        r = rng.normal(size=data.shape)
        np.testing.assert_allclose(apply_projector(alpha, beta, v, r), np.einsum("ixy,iy->ix", ref, r), atol=1e-12)
        self.assertEqual(set(np.unique(bound[:40])), {0, 1, 2, 3})

    def test_slide_minimizes_over_the_free_parameters(self):
        data, model, K, proj = projection_on_a_curved_sheet()
        bound = proj["bound"].copy()
        bound[:40] = np.arange(40) % 4
        rng = np.random.default_rng(1)
        moved = proj["foot"] + rng.normal(scale=3.0, size=data.shape)  # the step moved the material points
        leaving, slid = Tangents(proj).slide(bound, moved, data)
        for i in range(len(data)):
            free = [d for d, flag in ((0, 1), (1, 2)) if not bound[i] & flag]
            delta = np.zeros(2)
            if free:
                J = np.column_stack([(proj["du"], proj["dv"])[d][i] for d in free])
                delta[free] = np.linalg.lstsq(J, data[i] - moved[i], rcond=None)[0]
            new = proj["params"][i] + delta
            np.testing.assert_allclose(slid[i], np.clip(new, 0.0, 1.0), atol=1e-12)
            out = sum(flag for d, flag in ((0, 1), (1, 2)) if d in free and not 0.0 <= new[d] <= 1.0)
            self.assertEqual(leaving[i], out, i)
        self.assertTrue(leaving.any())  # edges and corners were exercised


class NormalSystemTest(unittest.TestCase):
    degree = (3, 3)  # 16 basis values per point: the compiled sums' unrolled path

    def setUp(self):
        self.data, self.model, self.K, self.proj = projection_on_a_curved_sheet(degree=self.degree)
        self.bound = self.proj["bound"].copy()
        self.bound[:20] = np.arange(20) % 4

    def reference(self, eps, c):
        """Poles of the step from the dense normal equations."""
        proj, data = self.proj, self.data
        M = dense_projector(proj, self.bound)
        Q = M + eps * (np.eye(3) - M)
        s = proj["foot"]
        y = s + np.einsum("ixy,iy->ix", M, data - s)
        ncp = self.model.ncp
        B = collocation_matrix(proj["cp"], proj["R"], ncp).toarray()
        B3 = np.kron(B, np.eye(3))  # row 3 i + x, column 3 a + z
        Qb = np.zeros((3 * len(data), 3 * len(data)))
        for i, q in enumerate(Q):
            Qb[3 * i:3 * i + 3, 3 * i:3 * i + 3] = q
        H = np.kron(self.K.toarray(), np.eye(3)) + c * B3.T @ Qb @ B3
        return np.linalg.solve(H, c * B3.T @ Qb @ y.ravel()).reshape(-1, 3)

    def fast(self, eps, c, banded, threads=1):
        system = NormalSystem(self.K, threads)
        system.banded = banded  # both factorizations on the same (small) net
        alpha, beta, v = Tangents(self.proj).projectors(self.bound)
        qa, qb = alpha + eps * (1.0 - alpha), (1.0 - eps) * beta
        s = self.proj["foot"]
        y = s + apply_projector(alpha, beta, v, self.data - s)
        return system.solve(self.proj["cp"], self.proj["R"], qa, qb, v, apply_projector(qa, qb, v, y), c)

    def test_step_matches_the_dense_normal_equations(self):
        scale = np.abs(self.data).max()
        for eps, c in ((0.01, 1e5), (0.3, 10.0), (1.0, 1e3)):
            ref = self.reference(eps, c)
            for banded in (True, False):
                np.testing.assert_allclose(self.fast(eps, c, banded), ref, atol=1e-8 * scale,
                                           err_msg="eps %g, c %g, banded %s" % (eps, c, banded))
            # cells summed on two threads: the same sums
            np.testing.assert_array_equal(self.fast(eps, c, True, threads=2), self.fast(eps, c, True))

    def springs(self, bound, eps=0.01):
        alpha, beta, v = Tangents(self.proj).projectors(bound)
        qa, qb = alpha + eps * (1.0 - alpha), (1.0 - eps) * beta
        s = self.proj["foot"]
        y = s + apply_projector(alpha, beta, v, self.data - s)
        return qa, qb, v, apply_projector(qa, qb, v, y)

    def test_a_few_changed_springs_update_the_factorization(self):
        cp, R, c = self.proj["cp"], self.proj["R"], 1e5
        held = self.bound.copy()
        held[100:105] |= 1  # five more points held at an edge, as a step's second pass does
        self.assertGreater(np.count_nonzero(held != self.bound), 0)
        for banded in (True, False):
            system = NormalSystem(self.K)
            system.banded = banded
            system.solve(cp, R, *self.springs(self.bound), c)
            base = system._base
            updated = system.solve(cp, R, *self.springs(held), c)
            self.assertIs(system._base, base)  # updated, not factored again
            fresh = NormalSystem(self.K)
            fresh.banded = banded
            np.testing.assert_allclose(updated, fresh.solve(cp, R, *self.springs(held), c),
                                       atol=1e-9 * np.abs(self.data).max())
            # many changes (here ε: every spring) factor afresh
            system.solve(cp, R, *self.springs(held, eps=0.1), c)
            self.assertIsNot(system._base, base)

    def test_banded_path_unless_the_band_is_too_costly(self):
        self.assertTrue(NormalSystem(self.K).banded)
        for net, banded in (((30, 30), True), ((70, 70), False)):  # 70x70: 14,700 unknowns, half band 641
            big = plane_sheet(self.data, net, (3, 3))
            K = scalar_stiffness(big.model, thin_plate_material(big.lengths))
            self.assertEqual(NormalSystem(K).banded, banded, net)


class ShapeSettledTest(unittest.TestCase):
    """The stopping rule: the rms of the distances' change decides; single
    points (the creep at free edges) may move up to LOCAL_SLACK times more."""

    def setUp(self):
        self.before = np.full(1000, 0.2)  # rms 0.2: limit 1e-6 (100 + 2000) = 2.1e-3
        self.limit = 1e-6 * (100.0 + 1e4 * 0.2)

    def settled(self, change):
        return shape_settled(self.before, self.before + change, 1e-6, 100.0)

    def test_a_few_creeping_points_do_not_keep_the_fit_going(self):
        change = np.zeros(1000)
        change[:10] = 5.0 * self.limit  # rms 0.5 limit
        self.assertTrue(self.settled(change))

    def test_every_point_moving_does(self):
        self.assertFalse(self.settled(np.full(1000, 1.1 * self.limit)))
        self.assertTrue(self.settled(np.full(1000, 0.9 * self.limit)))

    def test_one_point_moving_far_does(self):
        change = np.zeros(1000)
        change[0] = 1.1 * LOCAL_SLACK * self.limit  # rms far below the limit
        self.assertFalse(self.settled(change))

    def test_no_data(self):
        self.assertTrue(shape_settled(np.zeros(0), np.zeros(0), 1e-6, 1.0))


class NormalSystemOtherDegreesTest(NormalSystemTest):
    degree = (1, 2)  # 6 basis values per point: the compiled sums' general path


if __name__ == "__main__":
    unittest.main()
