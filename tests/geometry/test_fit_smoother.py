# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/_fit_smoother.py: the influence matrix and GCV of the spring fit.

References: the dense hat matrix H = c B (K + c BᵀB)⁻¹ Bᵀ formed here with
numpy, the GCV score evaluated from it, and the Simulation's own spring
equilibrium (Simulation.add_springs + relax) at the same correspondences.
"""

import unittest

import numpy as np

import DNurbsWorkbench as dn
from DNurbsWorkbench.geometry import _fit_samples as samples
from DNurbsWorkbench.geometry._fit_frame import plane_sheet, thin_plate_material
from DNurbsWorkbench.geometry._fit_relax import SpringFit, scalar_stiffness
from DNurbsWorkbench.geometry._fit_smoother import LinearSmoother, choose_c
from DNurbsWorkbench.geometry._fit_spatial import collocation


def setup(n=400, net=(8, 8), seed=2):
    data = samples.noisy_scan(n, noise=0.3, seed=seed)
    sheet = plane_sheet(data, net, (3, 3))
    material = thin_plate_material(sheet.lengths)
    K = scalar_stiffness(sheet.model, material)
    _, B = collocation(sheet.model, sheet.params)
    return data, sheet, material, K, B


def dense_hat(K, B, c):
    K, B = K.toarray(), B.toarray()
    return c * B @ np.linalg.solve(K + c * B.T @ B, B.T)


class SmootherTest(unittest.TestCase):
    def setUp(self):
        self.data, self.sheet, self.material, self.K, self.B = setup()

    def test_exact_trace_and_fit_match_the_dense_hat_matrix(self):
        sm = LinearSmoother(self.K, self.B, self.data, trace="exact")
        for c in (1e-2, 1.0, 1e2, 1e4, 1e6):
            H = dense_hat(self.K, self.B, c)
            self.assertAlmostEqual(sm.trace(c), np.trace(H), delta=1e-7 * max(1.0, np.trace(H)))
            np.testing.assert_allclose(sm.fitted(c), H @ self.data, atol=1e-7 * np.abs(self.data).max())
            r = self.data - H @ self.data
            n = len(self.data)
            ref = (np.sum(r * r) / (3 * n)) / (1 - np.trace(H) / n) ** 2
            self.assertAlmostEqual(sm.gcv(c), ref, delta=1e-7 * ref)

    def test_hutchinson_estimates_the_trace(self):
        exact = LinearSmoother(self.K, self.B, self.data, trace="exact")
        est = LinearSmoother(self.K, self.B, self.data, trace="hutchinson", probes=200, seed=1)
        self.assertIn("Hutchinson", est.describe())
        for c in (1.0, 1e3, 1e5):
            t = exact.trace(c)
            # std of the estimate <= sqrt(2 tr H / probes) (eigenvalues of H in [0, 1])
            self.assertLess(abs(est.trace(c) - t), 4 * np.sqrt(2 * t / 200) + 1e-9)
            np.testing.assert_allclose(est.fitted(c), exact.fitted(c), atol=1e-7 * np.abs(self.data).max())

    def test_chosen_c_minimizes_the_score(self):
        sm = LinearSmoother(self.K, self.B, self.data)
        info = choose_c(sm)
        self.assertFalse(info["at_bound"])
        for f in (0.5, 0.8, 1.25, 2.0):
            self.assertLessEqual(info["score"], sm.gcv(f * info["c"]) * (1 + 1e-9))
        self.assertAlmostEqual(info["edf"], np.trace(dense_hat(self.K, self.B, info["c"])), delta=1e-6)

    def test_smoother_is_the_simulations_equilibrium(self):
        # At fixed correspondences the Simulation's spring set relaxes to H(c) D.
        sm = LinearSmoother(self.K, self.B, self.data)
        for c in (10.0, 1e4):
            fit = SpringFit(self.sheet.model, self.material, self.data, self.sheet.params, c, self.K)
            fit.run(1, 1e-9, 1.0, follow=False)
            np.testing.assert_allclose(fit.model.poles.reshape(-1, 3), sm.poles(c),
                                       atol=1e-8 * np.abs(self.data).max())


if __name__ == "__main__":
    unittest.main()
