# SPDX-License-Identifier: GPL-3.0-or-later
"""Integrators (eqs. 29, 34, 47) and relax() against analytic solutions."""
import unittest

import numpy as np
import scipy.linalg

import DNurbsWorkbench.solver as S
from tests.solver.models import open_knots, wavy_curve, wavy_surface


def straight_curve(n, p, z=0.0):
    # Poles at the Greville abscissae: x(u) = u exactly.
    k = open_knots(n, p)
    P = np.zeros((n, 3))
    P[:, 0] = [sum(k[i + 1:i + p + 1]) / p for i in range(n)]
    P[:, 2] = z * np.sin(np.linspace(0, 3, n))
    return S.Curve(P, np.ones(n), k, p)


class AnalyticTest(unittest.TestCase):
    """Exact polynomial solutions lie in the spline space, so the discrete
    energy minimum must reproduce them to round-off."""

    def test_string_under_uniform_load_is_a_parabola(self):
        # -α c'' = f with c(0), c(1) fixed: c = a + (b - a) u + f u (1 - u) / (2α).
        n, alpha, f = 9, 2.5, np.array([0.0, 0.3, -1.2])
        for weights in ("frozen", "dynamic"):
            c = wavy_curve(n=n, p=3, rational=False)
            a, b = c.poles[0], c.poles[-1]
            C = S.Constraints(c).fix([0, n - 1])
            sim = S.Simulation(c, S.Material(tension=alpha, rigidity=0.0), C, weights=weights)
            sim.add_force(f)
            r = sim.relax(tol=1e-12)
            self.assertTrue(r["converged"], r)
            m = sim.model
            for u in np.linspace(0, 1, 17):
                exact = a + (b - a) * u + f * u * (1 - u) / (2 * alpha)
                np.testing.assert_allclose(m.evaluate(u), exact, atol=1e-9, err_msg=weights)

    def test_clamped_beam_under_uniform_load_is_the_quartic(self):
        # β c'''' = f, clamped ends (c = c' = 0): c = f u² (1 - u)² / (24 β).
        # Clamping: the two end control points of each side fixed.
        n, p, beta, f = 10, 4, 0.7, np.array([0.0, 0.0, 1.0])
        c = straight_curve(n, p)
        C = S.Constraints(c).fix([0, 1, n - 2, n - 1])
        sim = S.Simulation(c, S.Material(tension=0.0, rigidity=beta), C, weights="frozen")
        sim.add_force(f)
        self.assertTrue(sim.relax()["converged"])
        m = sim.model
        for u in np.linspace(0, 1, 13):
            self.assertAlmostEqual(m.evaluate(u)[2], u * u * (1 - u) ** 2 / (24 * beta), delta=1e-12)
            self.assertAlmostEqual(m.evaluate(u)[0], u, delta=1e-12)

    def test_membrane_with_two_free_edges_under_load(self):
        # α11 s_uu + α22 s_vv = -f, s fixed at u = 0 and 1, free (s_v = 0) at
        # v = 0 and 1: z = f u (1 - u) / (2 α11), independent of α22.
        nu, nv, p = 7, 5, 2
        u = np.linspace(0, 1, nu)
        P = np.zeros((nu, nv, 3))
        for j in range(nv):
            P[:, j, 0] = np.linspace(0, 1, nu)
            P[:, j, 1] = j / (nv - 1)
        s = S.Surface(P, np.ones((nu, nv)), open_knots(nu, p), open_knots(nv, p), p, p)
        ends = [i * nv + j for i in (0, nu - 1) for j in range(nv)]
        a11, fz = 1.7, 0.9
        sim = S.Simulation(s, S.Material(tension=(a11, 0.4), rigidity=0.0), S.Constraints(s).fix(ends),
                           weights="frozen")
        sim.add_force([0, 0, fz])
        self.assertTrue(sim.relax()["converged"])
        m = sim.model
        for uu in np.linspace(0, 1, 7):
            for vv in np.linspace(0, 1, 5):
                self.assertAlmostEqual(m.evaluate(uu, vv)[2], fz * uu * (1 - uu) / (2 * a11), delta=1e-12)


class SchemesTest(unittest.TestCase):
    def loaded_string(self, scheme, dt, weights="frozen"):
        n = 8
        c = wavy_curve(n=n, p=3, rational=True)
        C = S.Constraints(c).fix([0, n - 1])
        mat = S.Material(mass=1.0, damping=4.0, tension=2.0, rigidity=0.01)
        sim = S.Simulation(c, mat, C, dt=dt, scheme=scheme, weights=weights, cg_iterations=50, cg_tolerance=1e-10,
                           weight_penalty=1.0)
        sim.add_force([0.0, 0.0, 1.0])
        h = sim.add_spring(0.5, [0.5, 0.5, 0.5], 3.0)
        return sim, h

    def test_steady_state_equals_static_solution(self):
        # Frozen weights: one static solution, reached by every scheme. Dynamic
        # weights: equilibria form a family (weight scaling at least), so the
        # steady state must satisfy the static equations: relax() from it
        # has nothing left to do.
        # Dynamic weights: the weight penalty of §5.4 makes the minimum
        # unique (without it weights slide slowly along a flat valley).
        for weights, explicit_dt in (("frozen", 0.002), ("dynamic", 0.001)):
            ref, _ = self.loaded_string("implicit", 0.01, weights)
            self.assertTrue(ref.relax(tol=1e-12)["converged"])
            for scheme, dt, steps in (("implicit", 0.02, 3000), ("first_order", 0.05, 2000),
                                      ("explicit", explicit_dt, int(80 / explicit_dt))):
                sim, _ = self.loaded_string(scheme, dt, weights)
                sim.step(steps)
                for u in np.linspace(0, 1, 9):
                    np.testing.assert_allclose(sim.model.evaluate(u), ref.model.evaluate(u), atol=1e-7,
                                               err_msg="%s %s" % (scheme, weights))

    def test_damping_only_motion_loses_energy_monotonically(self):
        # M p'' + D p' = 0 from an initial velocity: ½ ṡᵀṡ can only decay.
        for weights in ("frozen", "dynamic"):
            for scheme, dt in (("implicit", 0.01), ("explicit", 0.01)):  # first-order: no momentum
                c = straight_curve(8, 3, z=0.3)
                sim = S.Simulation(c, S.Material(mass=1.0, damping=2.0, tension=0.0, rigidity=0.0), dt=dt,
                                   scheme=scheme, weights=weights, cg_iterations=200, cg_tolerance=1e-12)
                v = np.zeros(c.p.size)
                v[2::4] = np.sin(np.arange(8))
                v[1::4] = 0.5
                sim.velocity = v
                kin = []
                for _ in range(100):
                    sim.step(1)
                    e = sim.energy()
                    kin.append(e["kinetic"] + e["weight_kinetic"])
                d = np.diff(kin)
                self.assertTrue(np.all(d <= 1e-12 * kin[0]), "%s %s: rose by %g" % (scheme, weights, d.max()))
                self.assertLess(kin[-1], 0.5 * kin[0])

    def test_damped_elastic_motion_loses_energy_monotonically(self):
        # Unconditionally stable schemes with K: T + U decays monotonically.
        for scheme in ("implicit", "first_order"):
            c = straight_curve(8, 3, z=0.3)
            sim = S.Simulation(c, S.Material(mass=1.0, damping=2.0, tension=1.0, rigidity=0.1),
                               S.Constraints(c).fix([0, 7]), dt=0.01, scheme=scheme, weights="frozen",
                               cg_iterations=100, cg_tolerance=1e-12)
            energies = []
            for _ in range(200):
                sim.step(1)
                e = sim.energy()
                energies.append(e["kinetic"] + e["potential"])
            d = np.diff(energies)
            self.assertTrue(np.all(d <= 1e-12 * energies[0]), "%s: energy rose by %g" % (scheme, d.max()))
            self.assertLess(energies[-1], 0.9 * energies[0])

    def test_explicit_stability_limit(self):
        # Undamped central differences (eq. 47 with D = 0) are stable iff
        # Δt < 2 / ω_max, ω_max² the largest eigenvalue of K x = ω² M x.
        n = 7
        c = straight_curve(n, 3, z=0.2)
        mat = S.Material(mass=1.0, damping=0.0, tension=1.0, rigidity=0.0)
        M, _, K = S.matrices(c, mat, weights="frozen")
        free = [4 * i + k for i in range(1, n - 1) for k in range(3)]
        w2 = scipy.linalg.eigh(K.toarray()[np.ix_(free, free)], M.toarray()[np.ix_(free, free)], eigvals_only=True)
        limit = 2.0 / np.sqrt(w2.max())
        for factor, stable in ((0.97, True), (1.03, False)):
            sim = S.Simulation(c, mat, S.Constraints(c).fix([0, n - 1]), dt=factor * limit, scheme="explicit",
                               weights="frozen", cg_iterations=200, cg_tolerance=1e-13)
            grown = False
            try:
                for _ in range(40):
                    sim.step(50)
                    if np.abs(sim.p).max() > 1e3:
                        grown = True
                        break
            except RuntimeError:
                grown = True
            self.assertEqual(not grown, stable, "dt = %.2f x limit" % factor)


class BadInputTest(unittest.TestCase):
    def test_bad_models(self):
        P = np.random.rand(5, 3)
        w = np.ones(5)
        k = open_knots(5, 3)
        cases = [
            (lambda: S.Curve(P[:4], w, k, 3), "weights"),
            (lambda: S.Curve(P, w, k[:-1], 3), "knots"),
            (lambda: S.Curve(P, w, k[::-1], 3), "decreasing"),
            (lambda: S.Curve(P, w, [0, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1.0], 3), "multiplicity"),
            (lambda: S.Curve(P, -w, k, 3), "weight"),
            (lambda: S.Curve(P, np.r_[1, 1, 0, 1, 1.0], k, 3), "weight"),
            (lambda: S.Curve(np.where(P > 0.5, np.nan, P), w, k, 3), "NaN"),
            (lambda: S.Curve(P, w, [0, 0, 0, 0, np.inf, 1, 1, 1, 1], 3), "NaN"),
            (lambda: S.Curve(P, w, open_knots(5, 6), 6), "degree"),
            (lambda: S.Curve(P, w, [0, 1, 2, 3, 4, 4], 3, periodic=True), "period"),
            (lambda: S.Curve(P, w, [0, 1, 1, 1, 1, 5], 3, periodic=True), "multiplicity"),
        ]
        for make, word in cases:
            with self.assertRaises(ValueError) as cm:
                make()
            self.assertIn(word.lower(), str(cm.exception).lower())

    def test_bad_simulation_arguments(self):
        c = wavy_curve()
        with self.assertRaisesRegex(ValueError, "dt"):
            S.Simulation(c, dt=0.0)
        with self.assertRaisesRegex(ValueError, "dt"):
            S.Simulation(c, dt=-1.0)
        with self.assertRaisesRegex(ValueError, "scheme"):
            S.Simulation(c, scheme="rk4")
        with self.assertRaisesRegex(ValueError, "weights"):
            S.Simulation(c, weights="soft")
        with self.assertRaisesRegex(ValueError, "mass"):
            S.Material(mass=-1)
        with self.assertRaisesRegex(ValueError, "finite"):
            S.Material(tension=float("nan"))
        sim = S.Simulation(c)
        with self.assertRaisesRegex(ValueError, "domain"):
            sim.add_spring(1.5, [0, 0, 0], 1.0)
        with self.assertRaisesRegex(ValueError, "target"):
            sim.add_spring(0.5, [0, np.nan, 0], 1.0)
        with self.assertRaisesRegex(ValueError, "stiffness"):
            sim.add_spring(0.5, [0, 0, 0], -1.0)
        with self.assertRaisesRegex(ValueError, "p"):
            sim.p = np.ones(3)
        s = wavy_surface()
        with self.assertRaisesRegex(ValueError, "tension"):
            S.Simulation(s, S.Material(tension=(1, 2, 3)))


class ConvergenceOfExtrapolationTest(unittest.TestCase):
    def test_extrapolated_and_constant_matrices_reach_equilibrium(self):
        # Dynamic weights, eq. (30) extrapolation or constant matrices: the
        # motion settles at a static equilibrium either way.
        for extrapolate in (True, False):
            s = wavy_surface(nu=6, nv=6, pu=3, pv=3)
            sim = S.Simulation(s, S.Material(damping=3.0), S.Constraints(s).fix([0, 5, 30, 35]), dt=0.02,
                               extrapolate=extrapolate, cg_iterations=30, cg_tolerance=1e-8, weight_penalty=1.0)
            sim.add_spring(0.5, 0.5, [2.5, 2.5, 2.0], 5.0)
            sim.step(1500)
            before = sim.model
            r = sim.relax(tol=1e-8)
            self.assertTrue(r["converged"], r)
            for u, v in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.6)]:
                np.testing.assert_allclose(sim.model.evaluate(u, v), before.evaluate(u, v), atol=1e-5,
                                           err_msg="extrapolate=%s" % extrapolate)


class DynamicRelaxEndStateTest(unittest.TestCase):
    def test_positions_are_the_exact_equilibrium_for_the_weights_reached(self):
        # Whether the weights converged or stalled in a flat valley, the
        # positions returned must be the frozen-weight equilibrium for them:
        # an independent frozen solve from the result must not move it.
        s = wavy_surface(nu=6, nv=6, pu=3, pv=3)
        held = [i * 6 + j for i in (0, 5) for j in range(6)]
        sim = S.Simulation(s, S.Material(), S.Constraints(s).fix(held), weights="dynamic")
        sim.add_spring(0.3, 0.5, [1.5, 2.5, 2.0], 20.0)
        sim.add_spring(0.7, 0.4, [3.5, 2.0, -1.0], 10.0)
        r = sim.relax(tol=1e-9, max_steps=100000)
        self.assertTrue(r["converged"], r)
        self.assertIn("weights_stalled", r)
        result = sim.model
        self.assertGreater(np.ptp(result.weights), 1e-6, "the weights should have moved")
        frozen = S.Simulation(result, S.Material(), S.Constraints(result).fix(held), weights="frozen")
        frozen.add_spring(0.3, 0.5, [1.5, 2.5, 2.0], 20.0)
        frozen.add_spring(0.7, 0.4, [3.5, 2.0, -1.0], 10.0)
        self.assertTrue(frozen.relax(tol=1e-12)["converged"])
        np.testing.assert_allclose(frozen.model.poles, result.poles, atol=1e-6)


if __name__ == "__main__":
    unittest.main()
