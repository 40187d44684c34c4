# SPDX-License-Identifier: GPL-3.0-or-later
"""Constraints (§5.2-5.3): reduction p = G q + q0, the constrained schemes and
Baumgarte stabilization, checked against direct evaluation of each constraint
and against scipy's natural cubic spline."""
import unittest

import numpy as np
import scipy.interpolate
import scipy.sparse as sp

import DNurbsWorkbench.solver as S
from tests.solver.models import open_knots, wavy_surface


def flat_surface(nu=6, nv=5, p=3, z=None, tilt=(0.0, 0.0)):
    ku, kv = open_knots(nu, p), open_knots(nv, p)
    gu = [sum(ku[i + 1:i + p + 1]) / p for i in range(nu)]
    gv = [sum(kv[i + 1:i + p + 1]) / p for i in range(nv)]
    P = np.zeros((nu, nv, 3))
    for i, u in enumerate(gu):
        for j, v in enumerate(gv):
            P[i, j] = [3 * u, 2 * v, tilt[0] * 3 * u + tilt[1] * 2 * v]
    if z is not None:
        P[..., 2] += z
    return S.Surface(P, np.ones((nu, nv)), ku, kv, p, p)


class LinearConstraintsHoldTest(unittest.TestCase):
    def test_every_constraint_holds_after_every_step(self):
        rng = np.random.RandomState(4)
        for weights in ("frozen", "dynamic"):
            for scheme, dt in (("implicit", 0.01), ("explicit", 0.0005), ("first_order", 0.01)):
                s = wavy_surface(nu=6, nv=6, pu=3, pv=3)
                N = s.p.size
                C = S.Constraints(s).fix([0, 5])
                C.fix_coordinates(14, "z", values=[0.7])
                A = np.zeros((2, N))
                A[0, [4 * 20, 4 * 21, 4 * 22 + 2]] = [1.0, -2.0, 0.5]
                A[1, [4 * 30 + 1, 4 * 31 + 1]] = [1.0, 1.0]
                b = np.array([-0.3, -9.5])
                C.linear(A, b)
                if weights == "frozen":
                    C.point(0.4, 0.6, [2.0, 2.5, 1.0])
                    C.normal(0.7, 0.3, [0.1, 0.2, 1.0])
                sim = S.Simulation(s, S.Material(damping=2.0), C, dt=dt, scheme=scheme, weights=weights,
                                   cg_iterations=40, cg_tolerance=1e-8)
                sim.add_force([0.0, 0.3, -1.0])
                sim.add_spring(0.5, 0.5, [2.5, 2.5, 3.0], 4.0)
                p0 = s.p
                for _ in range(30):
                    sim.step(1)
                    p = sim.p
                    m = sim.model
                    tag = "%s %s" % (scheme, weights)
                    np.testing.assert_allclose(p[[0, 1, 2, 20, 21, 22]], p0[[0, 1, 2, 20, 21, 22]], atol=1e-10, err_msg=tag)
                    self.assertAlmostEqual(p[4 * 14 + 2], 0.7, delta=1e-10, msg=tag)
                    np.testing.assert_allclose(A @ p + b, 0.0, atol=1e-10, err_msg=tag)
                    if weights == "frozen":
                        np.testing.assert_allclose(m.evaluate(0.4, 0.6), [2.0, 2.5, 1.0], atol=1e-10, err_msg=tag)
                        d = m.derivatives(0.7, 0.3, order=1)
                        n = np.array([0.1, 0.2, 1.0]) / np.linalg.norm([0.1, 0.2, 1.0])
                        self.assertLess(abs(d[1] @ n), 1e-10, tag)
                        self.assertLess(abs(d[2] @ n), 1e-10, tag)
                self.assertGreater(np.abs(sim.p - p0).max(), 1e-3, "the model did move")


class BaumgarteTest(unittest.TestCase):
    def test_drift_decays_like_exp_minus_a_t(self):
        # Dynamic weights: the point constraint is nonlinear (eqs. 25-27).
        # Start it violated on a relaxed patch: its error follows C(0) e^{-at}.
        s = flat_surface(nu=7, nv=7, p=3)
        P = s.poles
        P[..., 2] = 0.1 * np.sin(P[..., 0]) * np.cos(P[..., 1])
        s = S.Surface(P, 1 + 0.2 * np.cos(P[..., 0] + P[..., 1]), s.knots_u, s.knots_v, 3, 3)
        edge = [i * 7 + j for i in range(7) for j in range(7) if i in (0, 6) or j in (0, 6)]
        rest = S.Simulation(s, S.Material(), S.Constraints(s).fix(edge), weights="frozen")
        rest.relax()
        s = rest.model
        target = s.evaluate(0.4, 0.5) + np.array([0.02, 0.0, 0.1])
        C = S.Constraints(s).fix(edge).point(0.4, 0.5, target)
        dt, a = 0.002, 20.0
        sim = S.Simulation(s, S.Material(damping=1.0), C, dt=dt, weights="dynamic", cg_iterations=50,
                           cg_tolerance=1e-10)
        sim.set_baumgarte(a)
        self.assertEqual(sim.reduction["nonlinear"], 1)
        c0 = np.linalg.norm(sim.constraint_values())
        drift = []
        for _ in range(150):
            sim.step(1)
            drift.append(np.linalg.norm(sim.constraint_values()))
        expected = c0 * np.exp(-a * dt * np.arange(1, 151))
        rel = np.abs(np.array(drift) - expected) / c0
        self.assertLess(rel.max(), 0.03, rel.max())
        self.assertLess(drift[-1], 0.01 * c0)

    def test_normal_constraint_holds_at_equilibrium(self):
        s = wavy_surface(nu=6, nv=6, pu=3, pv=3)
        n = np.array([0.3, -0.2, 1.0])
        C = S.Constraints(s).fix([0, 5, 30, 35]).normal(0.4, 0.6, n)
        sim = S.Simulation(s, S.Material(), C, weights="frozen")
        r = sim.relax(tol=1e-10)
        self.assertTrue(r["converged"], r)
        m = sim.model
        self.assertLess(np.linalg.norm(np.cross(m.normal(0.4, 0.6), n / np.linalg.norm(n))), 1e-8)


class RedundantAndInconsistentTest(unittest.TestCase):
    def test_redundant_rows_are_dropped_and_counted(self):
        s = flat_surface()
        C = S.Constraints(s).fix([3, 4]).fix([4])
        G, q0 = C.reduce()
        self.assertEqual(C.info["redundant"], 3)
        self.assertEqual(G.shape, (s.p.size, s.p.size - 6))
        # Three equivalent ways of holding x: also redundant, not inconsistent.
        A = np.zeros((1, s.p.size))
        A[0, 4 * 3] = 2.0
        C.linear(A, [-2.0 * s.p[4 * 3]])
        C.reduce()
        self.assertEqual(C.info["redundant"], 4)

    def test_inconsistent_rows_raise_naming_them(self):
        s = flat_surface()
        C = S.Constraints(s).fix([7])
        A = np.zeros((1, s.p.size))
        A[0, 4 * 7] = 1.0
        C.linear(A, [-(s.p[4 * 7] + 1.0)], label="x of pole 7 moved by 1")
        with self.assertRaises(ValueError) as cm:
            C.reduce()
        text = str(cm.exception)
        self.assertIn("x of pole 7 moved by 1", text)
        self.assertIn("fix control points 7", text)
        # Least squares: met as well as possible, residual reported.
        G, q0 = C.reduce(least_squares=True)
        self.assertAlmostEqual(C.info["residual"], 0.5, delta=1e-9)  # normalized rows: half the gap each

    def test_fixing_removes_columns_and_adds_nothing_dense(self):
        s = wavy_surface(nu=12, nv=12, pu=3, pv=3)
        C = S.Constraints(s).fix(list(range(0, 144, 5)))
        G, q0 = C.reduce()
        self.assertEqual(G.nnz, G.shape[1])  # one unit entry per free coordinate


class NaturalSplineTest(unittest.TestCase):
    def test_bending_only_curve_through_points_at_its_knots_is_the_natural_spline(self):
        # min ∫|c''|² through y_k at the knots u_k: the natural cubic spline.
        uk = np.array([0.0, 0.13, 0.3, 0.52, 0.6, 0.81, 1.0])
        rng = np.random.RandomState(2)
        yk = rng.rand(uk.size, 3)
        knots = [0.0] * 4 + list(uk[1:-1]) + [1.0] * 4
        n = len(knots) - 4
        c = S.Curve(rng.rand(n, 3), np.ones(n), knots, 3)
        C = S.Constraints(c).fix_weights()
        for u, y in zip(uk, yk):
            C.point(u, y)
        sim = S.Simulation(c, S.Material(tension=0.0, rigidity=1.0), C, weights="frozen")
        self.assertTrue(sim.relax(tol=1e-13)["converged"])
        ref = scipy.interpolate.CubicSpline(uk, yk, bc_type="natural")
        for u in np.linspace(0, 1, 41):
            np.testing.assert_allclose(sim.model.evaluate(u), ref(u), atol=1e-8)


def normal_curvature(surface, u, v, d):
    D = surface.derivatives(u, v, order=2)
    n = np.cross(D[1], D[2])
    n /= np.linalg.norm(n)
    E = np.array([[D[1] @ D[1], D[1] @ D[2]], [D[1] @ D[2], D[2] @ D[2]]])
    a, b = np.linalg.solve(E, [d @ D[1], d @ D[2]])
    t = a * D[1] + b * D[2]
    return (a * a * (D[3] @ n) + 2 * a * b * (D[4] @ n) + b * b * (D[5] @ n)) / (t @ t), n


class BoundaryContinuityTest(unittest.TestCase):
    def test_g1_and_g2_to_a_surface_along_a_boundary(self):
        # Patch B meets the tilted plane A along A's v1 boundary: boundary
        # curve, tangent plane (G1) and normal curvature (G2) imposed, then
        # relaxed. With a plane the conditions are splines in u like B's rows,
        # so holding them at the Greville sites holds them everywhere.
        A = flat_surface(nu=6, nv=4, tilt=(0.3, -0.2))
        A_edge = S.Curve(A.poles[:, -1], np.ones(6), A.knots_u, 3)
        P = np.zeros((6, 6, 3))
        for i in range(6):
            for j in range(6):
                P[i, j] = A.poles[i, -1] + np.array([0.1 * np.cos(i), 0.4 * j, 0.3 * np.sin(j + i)])
        B = S.Surface(P, np.ones((6, 6)), A.knots_u, open_knots(6, 3), 3, 3)
        C = S.Constraints(B).boundary_curve("v0", A_edge)
        C.tangent("v0", A).curvature("v0", A)
        C.fix([i * 6 + 5 for i in range(6)] + [i * 6 + 4 for i in range(6)])
        sim = S.Simulation(B, S.Material(tension=0.1, rigidity=1.0), C, weights="frozen")
        self.assertTrue(sim.relax()["converged"])
        Bm = sim.model
        worst_gap = worst_angle = worst_dk = 0.0
        for u in np.linspace(0, 1, 37):
            pa, pb = A.evaluate(u, 1.0), Bm.evaluate(u, 0.0)
            worst_gap = max(worst_gap, np.linalg.norm(pa - pb))
            ta = A.derivatives(u, 1.0, order=1)[1]
            na, nb = A.normal(u, 1.0), Bm.normal(u, 0.0)
            # atan2 keeps small angles accurate (arccos near 1 does not).
            worst_angle = max(worst_angle, np.arctan2(np.linalg.norm(np.cross(na, nb)), abs(na @ nb)))
            cross = np.cross(na, ta)
            ka, nka = normal_curvature(A, u, 1.0, cross)
            kb, nkb = normal_curvature(Bm, u, 0.0, cross)
            worst_dk = max(worst_dk, abs(ka * np.sign(nka @ na) - kb * np.sign(nkb @ na)))
        self.assertLess(worst_gap, 1e-12)
        self.assertLess(worst_angle, 1e-9)
        self.assertLess(worst_dk, 1e-9)
        # The patch did bend: its far rows are where they were.
        self.assertGreater(np.abs(Bm.poles[:, 3] - P[:, 3]).max(), 1e-3)

    def test_c2_between_two_patches(self):
        P = wavy_surface(nu=6, nv=5, pu=3, pv=3, rational=False)
        Q = S.Surface(P.poles + np.array([0, 5.0, 0]), np.ones((6, 5)), P.knots_u, P.knots_v, 3, 3)
        C = S.Constraints([P, Q]).continuity("v1", 1, "v0", order=2, model=0)
        C.fix([i * 5 + j for i in range(6) for j in (0, 1)], model=0)
        C.fix([i * 5 + j for i in range(6) for j in (3, 4)], model=1)
        sim = S.Simulation([P, Q], S.Material(rigidity=1.0, tension=0.1), C, weights="frozen")
        self.assertTrue(sim.relax()["converged"])
        a, b = sim.models
        for u in np.linspace(0, 1, 23):
            da, db = a.derivatives(u, 1.0), b.derivatives(u, 0.0)
            for term in (0, 2, 5):  # s, s_v, s_vv
                np.testing.assert_allclose(da[term], db[term], atol=1e-9)


if __name__ == "__main__":
    unittest.main()
