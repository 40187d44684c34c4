# SPDX-License-Identifier: GPL-3.0-or-later
"""Trivariate D-NURBS physics: mass and damping (eqs. 12, 14), the thin-plate-under-
tension energy generalized to three parameters (eq. 15 with tension on s_u, s_v, s_w
and rigidity on s_uu, s_uv, s_uw, s_vv, s_vw, s_ww), the null space of K, and
equilibria and motions with known answers.

References: tensor Gauss-Legendre quadrature written here (numpy's nodes) of the
dense jacobian() and of finite differences of evaluate(); analytic solutions of
the continuous problem that the spline space contains exactly; an independent
linear solve (held control points eliminated by hand) for springs.
"""
import unittest

import numpy as np
import scipy.linalg

import DNurbsWorkbench.solver as S
from tests.solver.models import open_knots
from tests.solver.test_volume_geometry import wavy_volume

TENSION_NAMES = ("u", "v", "w")
RIGIDITY_NAMES = ("uu", "uv", "uw", "vv", "vw", "ww")


def gauss_rule(volume, points):
    """(params (k, 3), weights (k,)): a tensor Gauss rule with `points` nodes per knot span."""
    x, w = np.polynomial.legendre.leggauss(points)
    per_dim = []
    for d in range(3):
        xs, ws = [], []
        for lo, hi in volume.spans(d):
            xs += list(lo + (x + 1) * (hi - lo) / 2)
            ws += list(w * (hi - lo) / 2)
        per_dim.append((np.array(xs), np.array(ws)))
    U = np.stack(np.meshgrid(*[a for a, _ in per_dim], indexing="ij"), axis=-1).reshape(-1, 3)
    W = np.einsum("i,j,k->ijk", *[b for _, b in per_dim]).ravel()
    return U, W


def greville_volume(counts, degrees, lengths=(1.0, 1.0, 1.0), knots=None):
    """Non-rational volume whose poles sit at the Greville abscissae: s(u, v, w) = (u, v, w)."""
    if knots is None:
        knots = [open_knots(n, p, 0.0, L) for n, p, L in zip(counts, degrees, lengths)]
    g = [np.array([sum(t[i + 1:i + p + 1]) / p for i in range(n)]) for t, n, p in zip(knots, counts, degrees)]
    P = np.stack(np.meshgrid(*g, indexing="ij"), axis=-1)
    return S.Volume(P, np.ones(counts), *knots, *degrees)


def material_with(kind, index, value=1.0):
    """A material with a single non-zero tension or rigidity component."""
    tension, rigidity = [0.0] * 3, [0.0] * 6
    (tension if kind == "tension" else rigidity)[index] = value
    return S.Material(mass=1.0, damping=1.0, tension=tension, rigidity=rigidity)


def fd_derivatives(volume, prm, h):
    """The 10 rows value, u, v, w, uu, uv, uw, vv, vw, ww by central differences."""
    f = lambda *x: volume.evaluate(*x)  # noqa: E731
    u = np.asarray(prm, float)
    e = np.eye(3) * h
    rows = [f(*u)]
    for d in range(3):
        rows.append((f(*(u + e[d])) - f(*(u - e[d]))) / (2 * h))
    for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)):
        if a == b:
            rows.append((f(*(u + e[a])) - 2 * rows[0] + f(*(u - e[a]))) / h ** 2)
        else:
            rows.append((f(*(u + e[a] + e[b])) - f(*(u + e[a] - e[b])) - f(*(u - e[a] + e[b]))
                         + f(*(u - e[a] - e[b]))) / (4 * h * h))
    return np.array(rows)


def free_position_dofs(volume, held=()):
    held = set(held)
    return np.array([4 * i + c for i in range(volume.ncp) if i not in held for c in range(3)])


def face_indices(counts, d, side):
    """Flat (row-major, last index fastest) indices of the control points on a lattice face."""
    nu, nv, nw = counts
    idx = np.arange(nu * nv * nw).reshape(counts)
    return np.take(idx, 0 if side == 0 else counts[d] - 1, axis=d).ravel()


class MassDampingTest(unittest.TestCase):

    def test_mass_matrix_is_the_integral_of_JtJ(self):
        # M = μ ∫ JᵀJ (eq. 12), with the weight columns (dynamic weights), rational volume.
        # The integrand is rational: both rules are converged (to ~1e-12) rather than
        # equal, the reference with more nodes than the solver's.
        vol = wavy_volume(counts=(3, 3, 3), degrees=(2, 1, 2))
        mu, gamma = 1.7, 0.4
        M, D, _ = S.matrices(vol, S.Material(mass=mu, damping=gamma, tension=0.0, rigidity=0.0),
                             quadrature=12)
        U, W = gauss_rule(vol, 16)
        ref = np.zeros(M.shape)
        for prm, wt in zip(U, W):
            J = vol.jacobian(*prm)
            ref += wt * (J.T @ J)
        ref *= mu
        self.assertLess(abs(M.toarray() - ref).max(), 1e-10 * abs(ref).max())
        # D = γ ∫ JᵀJ (eq. 14): the same integral with the damping density.
        self.assertLess(abs(D.toarray() - (gamma / mu) * ref).max(), 1e-10 * abs(ref).max())

    def test_mass_matrix_is_exact_for_a_polynomial_volume(self):
        # Non-rational: degree + 1 Gauss points integrate N_i N_j exactly.
        vol = wavy_volume(counts=(4, 3, 3), degrees=(3, 1, 2), rational=False)
        M, _, _ = S.matrices(vol, S.Material(mass=2.0, damping=1.0, tension=0.0, rigidity=0.0),
                             weights="frozen")
        U, W = gauss_rule(vol, 4)
        pos = free_position_dofs(vol)
        ref = np.zeros((pos.size, pos.size))
        for prm, wt in zip(U, W):
            J = vol.jacobian(*prm)[:, pos]
            ref += wt * (J.T @ J)
        self.assertLess(abs(M.toarray()[np.ix_(pos, pos)] - 2.0 * ref).max(), 1e-12 * abs(ref).max())

    def test_total_mass_is_mu_times_the_parameter_volume(self):
        # Translations: Tᵀ M T = μ ∫ 1 = μ |domain| (the partition of unity).
        vol = greville_volume((4, 3, 5), (2, 2, 3), lengths=(2.0, 0.5, 1.5))
        M, _, _ = S.matrices(vol, S.Material(mass=3.0, damping=1.0, tension=0, rigidity=0), weights="frozen")
        T = np.zeros(4 * vol.ncp)
        T[1::4] = 1.0
        self.assertAlmostEqual(T @ (M @ T), 3.0 * 2.0 * 0.5 * 1.5, delta=1e-12)


class EnergyTest(unittest.TestCase):

    def energy_by_quadrature(self, vol, kind, index, points, h):
        rows = (1 + index) if kind == "tension" else (4 + index)
        U, W = gauss_rule(vol, points)
        total = 0.0
        for prm, wt in zip(U, W):
            d = fd_derivatives(vol, prm, h)[rows]
            total += wt * d @ d
        return 0.5 * total

    def check_each_term(self, vol, points, h, rtol, quadrature=None):
        p = vol.p
        for kind, names in (("tension", TENSION_NAMES), ("rigidity", RIGIDITY_NAMES)):
            for index, name in enumerate(names):
                _, _, K = S.matrices(vol, material_with(kind, index), weights="frozen", quadrature=quadrature)
                U_matrix = 0.5 * p @ (K @ p)
                U_ref = self.energy_by_quadrature(vol, kind, index, points, h)
                self.assertGreater(U_ref, 1e-3, "%s %s: test volume too flat" % (kind, name))
                self.assertAlmostEqual(U_matrix / U_ref, 1.0, delta=rtol, msg="%s %s" % (kind, name))

    def test_each_of_the_nine_terms_polynomial_volume(self):
        # Quadratic in each parameter: central differences are exact and 3 Gauss
        # points per span integrate the squared derivatives exactly.
        vol = wavy_volume(counts=(3, 4, 3), degrees=(2, 2, 2), rational=False)
        self.check_each_term(vol, points=3, h=1e-3, rtol=1e-7)

    def test_each_of_the_nine_terms_rational_volume(self):
        vol = wavy_volume(counts=(3, 3, 4), degrees=(2, 2, 2), rational=True)
        self.check_each_term(vol, points=8, h=1e-4, rtol=1e-6, quadrature=8)

    def test_the_terms_add_up(self):
        # K is linear in the densities: the full material is the sum of its parts.
        vol = wavy_volume(counts=(3, 3, 3), degrees=(2, 2, 2))
        tension, rigidity = (0.5, 1.5, 2.5), (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
        _, _, K = S.matrices(vol, S.Material(tension=tension, rigidity=rigidity))
        parts = sum(value * S.matrices(vol, material_with(kind, i))[2]
                    for kind, values in (("tension", tension), ("rigidity", rigidity))
                    for i, value in enumerate(values))
        self.assertLess(abs(K - parts).max(), 1e-12 * abs(K).max())

    def test_stiffness_is_symmetric(self):
        vol = wavy_volume()
        for weights in ("dynamic", "frozen"):
            for A in S.matrices(vol, S.Material(tension=(1, 2, 3), rigidity=(1, 2, 3, 4, 5, 6)), weights=weights):
                self.assertLess(abs(A - A.T).max(), 1e-12 * abs(A).max())


class NullSpaceTest(unittest.TestCase):

    def eigenvalues(self, K, dofs):
        return scipy.linalg.eigvalsh(K.toarray()[np.ix_(dofs, dofs)])

    def test_tension_and_rigidity_leave_only_translations(self):
        vol = wavy_volume(counts=(4, 3, 4), degrees=(2, 2, 3), rational=False)
        _, _, K = S.matrices(vol, S.Material(tension=(1, 2, 0.5), rigidity=(0.3,) * 6), weights="frozen")
        ev = self.eigenvalues(K, free_position_dofs(vol))
        self.assertTrue(np.all(np.abs(ev[:3]) < 1e-10 * ev[-1]), ev[:5])
        self.assertGreater(ev[3], 1e-6 * ev[-1])
        for c in range(3):
            t = np.zeros(4 * vol.ncp)
            t[c::4] = 1.0
            self.assertLess(np.abs(K @ t).max(), 1e-10 * abs(K).max())

    def test_rigidity_alone_leaves_the_affine_maps(self):
        # All second derivatives vanish exactly for s affine in (u, v, w): 3 x 4 null
        # vectors, the affine images of the Greville lattice (linear precision).
        vol = greville_volume((4, 4, 3), (3, 2, 2))
        _, _, K = S.matrices(vol, S.Material(tension=0.0, rigidity=(1, 1, 1, 1, 1, 1)), weights="frozen")
        ev = self.eigenvalues(K, free_position_dofs(vol))
        self.assertTrue(np.all(np.abs(ev[:12]) < 1e-10 * ev[-1]), ev[:14])
        self.assertGreater(ev[12], 1e-6 * ev[-1])
        G = vol.poles.reshape(-1, 3)
        rng = np.random.RandomState(0)
        for _ in range(3):
            A, b = rng.randn(3, 3), rng.randn(3)
            v = np.zeros(4 * vol.ncp)
            v.reshape(-1, 4)[:, :3] = G @ A.T + b
            self.assertLess(np.abs(K @ v).max(), 1e-10 * abs(K).max() * np.abs(v).max())

    def test_dynamic_weights_add_the_weight_scaling(self):
        vol = wavy_volume(counts=(3, 3, 3), degrees=(2, 2, 2))
        _, _, K = S.matrices(vol, S.Material(tension=(1, 1, 1), rigidity=(0.2,) * 6))
        ev = scipy.linalg.eigvalsh(K.toarray())
        self.assertTrue(np.all(np.abs(ev[:4]) < 1e-10 * ev[-1]), ev[:6])
        self.assertGreater(ev[4], 1e-7 * ev[-1])
        g = np.zeros(4 * vol.ncp)
        g[3::4] = vol.weights.ravel()
        self.assertLess(np.abs(K @ g).max(), 1e-9 * abs(K).max() * np.abs(g).max())


class EquilibriumTest(unittest.TestCase):

    def test_bar_under_uniform_load_is_a_parabola(self):
        # Tension along u only, the faces u = 0 and u = L held, uniform force density f:
        # -α s_uu = f, so s = s0 + f u (L - u) / (2α), independent of v and w.
        L, alpha, f = 2.0, 1.7, np.array([0.3, -0.2, -1.1])
        counts = (5, 3, 4)
        vol = greville_volume(counts, (2, 1, 2), lengths=(L, 1.0, 0.5))
        held = np.concatenate([face_indices(counts, 0, 0), face_indices(counts, 0, 1)])
        sim = S.Simulation(vol, S.Material(tension=(alpha, 0.0, 0.0), rigidity=0.0),
                           S.Constraints(vol).fix(held), weights="frozen")
        sim.add_force(f)
        self.assertTrue(sim.relax(tol=1e-13)["converged"])
        rng = np.random.RandomState(2)
        for prm in rng.rand(25, 3) * [L, 1.0, 0.5]:
            u = prm[0]
            np.testing.assert_allclose(sim.model.evaluate(*prm), prm + f * u * (L - u) / (2 * alpha), atol=1e-11)

    def test_bar_measured_from_its_rest_shape_is_a_parabola_for_any_side_tension(self):
        # The free-form deformation energy U(p - p0) (rest shape p0: f_p += K p0): the
        # displacement d solves -α1 d_uu - α2 d_vv - α3 d_ww = f with d = 0 on the held
        # faces and zero normal derivative on the free ones: d = f u (L - u) / (2 α1).
        L, f = 1.5, np.array([0.0, 0.0, -2.0])
        counts = (4, 4, 3)
        vol = greville_volume(counts, (2, 2, 2), lengths=(L, 0.8, 0.6))
        material = S.Material(tension=(0.9, 2.0, 3.5), rigidity=0.0)
        _, _, K = S.matrices(vol, material, weights="frozen")
        held = np.concatenate([face_indices(counts, 0, 0), face_indices(counts, 0, 1)])
        sim = S.Simulation(vol, material, S.Constraints(vol).fix(held), weights="frozen")
        sim.set_generalized_force(K @ vol.p)
        sim.add_force(f)
        self.assertTrue(sim.relax(tol=1e-13)["converged"])
        for prm in np.random.RandomState(3).rand(25, 3) * [L, 0.8, 0.6]:
            u = prm[0]
            np.testing.assert_allclose(sim.model.evaluate(*prm), prm + f * u * (L - u) / (2 * 0.9), atol=1e-11)

    def test_held_face_and_spring_against_an_independent_solve(self):
        # min ½ (p - p0)ᵀ K (p - p0) + k/2 |s(u0) - d0|², face w = 0 held.
        counts = (4, 3, 4)
        vol = wavy_volume(counts=counts, degrees=(2, 2, 2), rational=False)
        material = S.Material(tension=(1.0, 0.5, 2.0), rigidity=(0.1, 0.2, 0.3, 0.1, 0.2, 0.3))
        _, _, K = S.matrices(vol, material, weights="frozen")
        p0 = vol.p
        held = face_indices(counts, 2, 0)
        springs = (((0.4, 0.6, 1.0), np.array([1.0, 1.5, 3.9]), 40.0),
                   ((0.8, 0.2, 0.7), np.array([4.2, 0.1, 2.0]), 15.0))
        sim = S.Simulation(vol, material, S.Constraints(vol).fix(held), weights="frozen")
        sim.set_generalized_force(K @ p0)
        for prm, target, k in springs:
            sim.add_spring(*prm, target, k)
        self.assertTrue(sim.relax(tol=1e-13)["converged"])
        # independent: unknowns are the free positions, d = p - p0
        free = free_position_dofs(vol, held)
        Kd = K.toarray()
        A = Kd[np.ix_(free, free)].copy()
        b = np.zeros(free.size)
        for prm, target, k in springs:
            J = vol.jacobian(*prm)[:, free]
            A += k * J.T @ J
            b += k * J.T @ (target - vol.evaluate(*prm))
        p_ref = p0.copy()
        p_ref[free] += np.linalg.solve(A, b)
        np.testing.assert_allclose(sim.p, p_ref, atol=1e-10 * np.abs(p0).max())
        # the held face did not move, the springs pulled
        np.testing.assert_allclose(sim.p.reshape(-1, 4)[held], p0.reshape(-1, 4)[held], atol=0)
        for prm, target, _ in springs:
            before = np.linalg.norm(vol.evaluate(*prm) - target)
            self.assertLess(np.linalg.norm(sim.model.evaluate(*prm) - target), 0.8 * before)

    def test_point_constraint_holds_a_material_point(self):
        counts = (4, 4, 4)
        vol = greville_volume(counts, (2, 2, 2))
        material = S.Material(tension=1.0, rigidity=0.1)
        _, _, K = S.matrices(vol, material, weights="frozen")
        held = (0.3, 0.7, 0.2)
        C = S.Constraints(vol).fix_weights().point(*held, vol.evaluate(*held))
        sim = S.Simulation(vol, material, C, weights="frozen")
        sim.set_generalized_force(K @ vol.p)
        sim.add_spring(0.5, 0.5, 1.0, [0.5, 0.9, 1.4], 50.0)
        self.assertTrue(sim.relax(tol=1e-13)["converged"])
        np.testing.assert_allclose(sim.model.evaluate(*held), held, atol=1e-12)
        self.assertGreater(np.linalg.norm(sim.model.evaluate(0.5, 0.5, 1.0) - [0.5, 0.5, 1.0]), 0.1)


class MotionTest(unittest.TestCase):

    def test_uniform_force_moves_a_free_volume_as_a_damped_rigid_body(self):
        # Measured from its rest shape (f_p += K p0), the volume's K annihilates
        # translations, so μ x'' + γ x' = f for every material point:
        # x(t) = (f/γ) (t - (μ/γ)(1 - exp(-γ t / μ))).
        mu, gamma, f, T = 2.0, 3.0, np.array([0.0, 1.0, -0.5]), 1.0
        vol = greville_volume((3, 4, 3), (2, 2, 1), lengths=(1.0, 2.0, 0.5))
        material = S.Material(mass=mu, damping=gamma, tension=1.0, rigidity=0.1)
        _, _, K = S.matrices(vol, material, weights="frozen")
        exact = (f / gamma) * (T - (mu / gamma) * (1 - np.exp(-gamma * T / mu)))
        errors = []
        for dt in (0.01, 0.005):
            sim = S.Simulation(vol, material, dt=dt, weights="frozen", cg_iterations=200, cg_tolerance=1e-13)
            sim.set_generalized_force(K @ vol.p)
            sim.add_force(f)
            sim.step(int(round(T / dt)))
            moved = sim.p.reshape(-1, 4)[:, :3] - vol.p.reshape(-1, 4)[:, :3]
            self.assertLess(np.abs(moved - moved[0]).max(), 1e-9, "the motion is not rigid")
            errors.append(np.linalg.norm(moved[0] - exact) / np.linalg.norm(exact))
        # The implicit scheme (eq. 29) is first-order accurate: halving dt halves the error.
        self.assertLess(errors[1], 6e-3)
        self.assertAlmostEqual(errors[1] / errors[0], 0.5, delta=0.05)

    def test_damped_elastic_motion_settles_at_the_static_solution(self):
        counts = (3, 3, 4)
        vol = greville_volume(counts, (2, 2, 2))
        material = S.Material(mass=1.0, damping=4.0, tension=1.0, rigidity=0.1)
        held = face_indices(counts, 2, 0)

        def simulation():
            sim = S.Simulation(vol, material, S.Constraints(vol).fix(held), dt=0.05, weights="frozen",
                               cg_iterations=200, cg_tolerance=1e-13)
            sim.add_force([0.4, 0.0, 0.2])
            return sim

        static = simulation()
        self.assertTrue(static.relax(tol=1e-13)["converged"])
        moving = simulation()
        energies = []
        for _ in range(60):
            moving.step(10)
            e = moving.energy()
            energies.append(e["kinetic"])
        np.testing.assert_allclose(moving.p, static.p, atol=1e-6)
        self.assertLess(energies[-1], 1e-12)


if __name__ == "__main__":
    unittest.main()
