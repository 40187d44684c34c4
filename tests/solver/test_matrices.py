# SPDX-License-Identifier: GPL-3.0-or-later
"""Mass, damping and stiffness matrices (eqs. 12, 14, 16).

References: the eigen-structure the theory predicts, and the deformation
energy of eq. (15) computed independently by fine midpoint quadrature with
finite-difference derivatives of evaluate().
"""
import unittest

import numpy as np

import DNurbsWorkbench.solver as S
from tests.solver.models import wavy_curve, wavy_surface


def gauge_vector(model):
    """(0, p_w): scaling all weights leaves the shape unchanged (eq. 5)."""
    v = np.zeros(model.p.size)
    v[3::4] = model.weights.ravel()
    return v / np.linalg.norm(v)


class MatricesTest(unittest.TestCase):
    mat = S.Material(mass=1.3, damping=0.7, tension=(0.8, 1.9), rigidity=(0.4, 0.6, 1.1))

    def test_symmetric(self):
        s = wavy_surface()
        for weights in ("dynamic", "frozen"):
            for A in S.matrices(s, self.mat, weights=weights):
                self.assertLess(abs(A - A.T).max(), 1e-12 * abs(A).max())

    def test_mass_and_damping_positive_definite_with_frozen_weights(self):
        s = wavy_surface()
        M, D, _ = S.matrices(s, self.mat, weights="frozen")
        pos = [i for i in range(M.shape[0]) if i % 4 != 3]
        for A in (M, D):
            ev = np.linalg.eigvalsh(A.toarray()[np.ix_(pos, pos)])
            self.assertGreater(ev.min(), 0.0)

    def test_mass_null_space_with_dynamic_weights_is_the_weight_scaling(self):
        # With weights as coordinates, J (0, p_w) = W p_w = 0 (eq. 5): M and D
        # are positive semidefinite with exactly that one null direction.
        s = wavy_surface()
        M, D, _ = S.matrices(s, self.mat)
        g = gauge_vector(s)
        for A in (M, D):
            A = A.toarray()
            ev, vec = np.linalg.eigh(A)
            self.assertGreater(ev[0], -1e-12 * ev[-1])
            self.assertLess(ev[0], 1e-10 * ev[-1])
            self.assertGreater(ev[1], 1e-8 * ev[-1])
            self.assertGreater(abs(vec[:, 0] @ g), 1 - 1e-8)

    def test_stiffness_null_space(self):
        # Tension + rigidity: U = 0 only for rigid translations (3) and the
        # weight scaling (1) with dynamic weights; translations only when frozen.
        s = wavy_surface()
        _, _, K = S.matrices(s, self.mat)
        ev = np.linalg.eigvalsh(K.toarray())
        self.assertGreater(ev[0], -1e-10 * ev[-1])
        self.assertTrue(np.all(ev[:4] < 1e-10 * ev[-1]), ev[:6])
        self.assertGreater(ev[4], 1e-8 * ev[-1])
        _, _, Kf = S.matrices(s, self.mat, weights="frozen")
        pos = [i for i in range(Kf.shape[0]) if i % 4 != 3]
        evf = np.linalg.eigvalsh(Kf.toarray()[np.ix_(pos, pos)])
        self.assertTrue(np.all(evf[:3] < 1e-10 * evf[-1]))
        self.assertGreater(evf[3], 1e-8 * evf[-1])
        # The translations really are null vectors.
        t = np.zeros(Kf.shape[0])
        t[0::4] = 1.0
        self.assertLess(np.abs(K @ t).max(), 1e-9 * abs(K).max())

    def test_energy_equals_independent_quadrature(self):
        # ½ pᵀ K p = U (eq. 15), U by a 2-D midpoint rule on a fine grid with
        # central differences of evaluate() for the derivatives.
        s = wavy_surface(nu=5, nv=4, pu=2, pv=2)
        _, _, K = S.matrices(s, self.mat, quadrature=8)
        p = s.p
        U_matrix = 0.5 * p @ (K @ p)
        # Midpoint rule within each knot span (the integrand jumps across
        # knots), Richardson-extrapolated from n and 2n points per span.
        h = 1e-5
        a11, a22 = self.mat.tension
        b11, b12, b22 = self.mat.rigidity
        f = s.evaluate

        def midpoints(spans, n):
            pts, wts = [], []
            for lo, hi in spans:
                pts += list(lo + (np.arange(n) + 0.5) * (hi - lo) / n)
                wts += [(hi - lo) / n] * n
            return zip(pts, wts)

        def energy(n):
            total = 0.0
            for u, du in midpoints(s.spans(0), n):
                for v, dv in midpoints(s.spans(1), n):
                    s0 = f(u, v)
                    su = (f(u + h, v) - f(u - h, v)) / (2 * h)
                    sv = (f(u, v + h) - f(u, v - h)) / (2 * h)
                    suu = (f(u + h, v) - 2 * s0 + f(u - h, v)) / h ** 2
                    svv = (f(u, v + h) - 2 * s0 + f(u, v - h)) / h ** 2
                    suv = (f(u + h, v + h) - f(u + h, v - h) - f(u - h, v + h) + f(u - h, v - h)) / (4 * h * h)
                    total += du * dv * (a11 * su @ su + a22 * sv @ sv + b11 * suu @ suu + b12 * suv @ suv
                                        + b22 * svv @ svv)
            return 0.5 * total
        U_ref = (4 * energy(60) - energy(30)) / 3
        self.assertAlmostEqual(U_matrix / U_ref, 1.0, delta=1e-4)

    def test_mass_matrix_integrates_jacobian_products(self):
        # M = ∫ μ JᵀJ (eq. 12) against a midpoint rule on the dense jacobian().
        c = wavy_curve(n=5, p=2)
        M, _, _ = S.matrices(c, S.Material(mass=2.0, damping=1.0, tension=0, rigidity=0), quadrature=10)
        a, b = c.domain()
        n = 4000
        ref = np.zeros(M.shape)
        for u in a + (np.arange(n) + 0.5) * (b - a) / n:
            J = c.jacobian(u)
            ref += J.T @ J
        ref *= 2.0 * (b - a) / n
        self.assertLess(np.abs(M.toarray() - ref).max() / np.abs(ref).max(), 1e-5)

    def test_quadrature_convergence_is_reported(self):
        # Rational integrands are not polynomial: entries converge as the
        # number of Gauss points grows (the paper uses 4-7).
        s = wavy_surface(nu=5, nv=4, pu=2, pv=2)
        Ks = [S.matrices(s, self.mat, quadrature=q)[2].toarray() for q in (3, 5, 7, 12)]
        errs = [np.abs(K - Ks[-1]).max() for K in Ks[:-1]]
        self.assertTrue(errs[0] > errs[1] > errs[2], errs)


if __name__ == "__main__":
    unittest.main()
