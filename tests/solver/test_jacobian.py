# SPDX-License-Identifier: GPL-3.0-or-later
"""The rational Jacobian J (eqs. 4-9) against finite differences of evaluate."""
import unittest

import numpy as np

from tests.solver.models import reference_curve_point, wavy_curve, wavy_surface


def fd_jacobian(model, params, h=1e-6):
    p0 = model.p
    J = np.zeros((3, p0.size))
    for k in range(p0.size):
        step = h * max(1.0, abs(p0[k]))
        pp = p0.copy()
        pp[k] += step
        model.p = pp
        a = model.evaluate(*params)
        pp[k] -= 2 * step
        model.p = pp
        b = model.evaluate(*params)
        J[:, k] = (a - b) / (2 * step)
    model.p = p0
    return J


class JacobianTest(unittest.TestCase):
    def models(self):
        return [
            (wavy_curve(rational=True), [(0.0,), (0.37,), (0.999,)]),
            (wavy_curve(rational=True, periodic=True), [(0.0,), (0.61,), (0.95,), (1.3,)]),
            (wavy_surface(rational=True), [(0.0, 0.0), (0.41, 0.73), (1.0, 0.5)]),
            (wavy_surface(rational=True, periodic_u=True), [(0.02, 0.3), (0.77, 0.9), (0.999, 0.1)]),
        ]

    def test_columns_match_finite_differences(self):
        for model, params in self.models():
            for prm in params:
                J = model.jacobian(*prm)
                Jfd = fd_jacobian(model, prm)
                scale = np.abs(Jfd).max()
                err = np.abs(J - Jfd).max() / scale
                self.assertLess(err, 1e-6, "model %s at %s" % (type(model).__name__, prm))

    def test_J_p_is_s(self):  # eq. (6)
        for model, params in self.models():
            for prm in params:
                s = model.evaluate(*prm)
                np.testing.assert_allclose(model.jacobian(*prm) @ model.p, s, atol=1e-12 * (1 + np.abs(s).max()))

    def test_Jdot_p_is_zero(self):  # Appendix A
        rng = np.random.RandomState(1)
        for model, params in self.models():
            p0 = model.p
            v = rng.randn(p0.size)
            for prm in params:
                eps = 1e-6
                model.p = p0 + eps * v
                Jp = model.jacobian(*prm)
                model.p = p0 - eps * v
                Jm = model.jacobian(*prm)
                model.p = p0
                Jdot = (Jp - Jm) / (2 * eps)
                self.assertLess(np.abs(Jdot @ p0).max(), 1e-6 * (1 + np.abs(Jdot).max() * np.abs(p0).max()))

    def test_parametric_derivatives_of_J(self):
        # J_u, J_v, J_uu, J_uv, J_vv as finite differences of J in u and v.
        model, params = self.models()[2]
        h = 1e-5
        for prm in [(0.41, 0.73), (0.2, 0.35)]:
            u, v = prm
            terms = {1: [(u + h, v), (u - h, v), 0], 2: [(u, v + h), (u, v - h), 0],
                     3: [(u + h, v), (u - h, v), 1], 4: [(u, v + h), (u, v - h), 1], 5: [(u, v + h), (u, v - h), 2]}
            for term, (a, b, base) in terms.items():
                fd = (model.jacobian(*a, term=base) - model.jacobian(*b, term=base)) / (2 * h)
                exact = model.jacobian(u, v, term=term)
                self.assertLess(np.abs(fd - exact).max() / (1 + np.abs(exact).max()), 1e-6, "term %d" % term)

    def test_evaluate_matches_reference_de_boor(self):
        for periodic in (False, True):
            c = wavy_curve(rational=True, periodic=periodic)
            for u in np.linspace(0, 1, 23):
                ref = reference_curve_point(c.poles, c.weights, list(c.knots), c.degree, periodic, u)
                np.testing.assert_allclose(c.evaluate(u), ref, atol=1e-12)


if __name__ == "__main__":
    unittest.main()
