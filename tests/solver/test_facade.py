# SPDX-License-Identifier: GPL-3.0-or-later
"""Facade conveniences the sculpt mode relies on: Surface.project, a spring's
stiffness changed through its handle, Simulation.material. References are
independent: scipy's minimizer from a dense grid, a freshly built simulation."""
import unittest

import numpy as np
import scipy.optimize

import DNurbsWorkbench.solver as S
from tests.solver.models import wavy_surface


def nearest_by_scipy(s, point):
    """Distance from `point` to surface `s` by a 60 x 60 grid and bounded L-BFGS."""
    (a, b), (c, d) = s.domain(0), s.domain(1)
    best = None
    for u0 in np.linspace(a, b, 60):
        for v0 in np.linspace(c, d, 60):
            dist = np.linalg.norm(s.evaluate(u0, v0) - point)
            if best is None or dist < best[0]:
                best = (dist, u0, v0)
    res = scipy.optimize.minimize(lambda x: np.sum((s.evaluate(*x) - point) ** 2), best[1:],
                                  bounds=[(a, b), (c, d)], method="L-BFGS-B",
                                  options={"ftol": 1e-15, "gtol": 1e-12})
    return np.sqrt(res.fun)


class ProjectTest(unittest.TestCase):
    def test_nearest_point_matches_an_independent_minimizer(self):
        rng = np.random.RandomState(7)
        for periodic in (False, True):
            s = wavy_surface(nu=7, nv=6, pu=3, pv=3, periodic_u=periodic)
            lo, hi = s.poles.reshape(-1, 3).min(0), s.poles.reshape(-1, 3).max(0)
            for _ in range(4):
                point = lo + (hi - lo) * rng.rand(3)
                u, v = s.project(point)
                got = np.linalg.norm(s.evaluate(u, v) - point)
                self.assertLessEqual(got, nearest_by_scipy(s, point) + 1e-7, (periodic, point))

    def test_periodic_direction_wraps_from_a_start_across_the_seam(self):
        s = wavy_surface(nu=7, nv=6, pu=3, pv=3, periodic_u=True)
        (a, b), (c, d) = s.domain(0), s.domain(1)
        target = s.evaluate(a + 0.02 * (b - a), 0.5 * (c + d))
        # Start just before the seam's other side: the answer lies across it.
        u, v = s.project(target, start=(b - 0.03 * (b - a), 0.5 * (c + d)))
        self.assertTrue(a <= u <= b)
        np.testing.assert_allclose(s.evaluate(u, v), target, atol=1e-9)

    def test_bad_point_raises(self):
        s = wavy_surface()
        with self.assertRaisesRegex(ValueError, "point"):
            s.project([0.0, np.nan, 1.0])


class SpringStiffnessTest(unittest.TestCase):
    def relaxed(self, stiffness, via_handle):
        s = wavy_surface(nu=6, nv=6, pu=3, pv=3, rational=False)
        held = [i * 6 + j for i in (0, 5) for j in range(6)]
        sim = S.Simulation(s, S.Material(), S.Constraints(s).fix(held), weights="frozen")
        h = sim.add_spring(0.5, 0.5, [2.5, 2.5, 4.0], 1.0 if via_handle else stiffness)
        if via_handle:
            sim.move_spring(h, stiffness=stiffness)
            self.assertEqual(sim.spring(h)[3], stiffness)
        self.assertTrue(sim.relax(tol=1e-12)["converged"])
        return sim.model

    def test_changed_stiffness_equals_a_spring_built_with_it(self):
        for k in (0.0, 7.5):
            np.testing.assert_allclose(self.relaxed(k, True).poles, self.relaxed(k, False).poles, atol=1e-9)

    def test_stiffer_spring_pulls_closer(self):
        gaps = [np.linalg.norm(self.relaxed(k, True).evaluate(0.5, 0.5) - [2.5, 2.5, 4.0]) for k in (1, 10, 100)]
        self.assertGreater(gaps[0], gaps[1])
        self.assertGreater(gaps[1], gaps[2])

    def test_negative_stiffness_raises(self):
        s = wavy_surface()
        sim = S.Simulation(s, S.Material())
        h = sim.add_spring(0.5, 0.5, [0, 0, 1], 1.0)
        with self.assertRaisesRegex(ValueError, "stiffness"):
            sim.move_spring(h, stiffness=-1.0)


class MaterialGetterTest(unittest.TestCase):
    def test_material_round_trip(self):
        s = wavy_surface()
        m = S.Material(mass=2.0, damping=0.5, tension=(0.1, 0.2), rigidity=(1.0, 2.0, 3.0))
        sim = S.Simulation(s, m)
        got = sim.material()
        self.assertEqual((got.mass, got.damping, got.tension, got.rigidity), (2.0, 0.5, (0.1, 0.2), (1.0, 2.0, 3.0)))
        sim.set_material(S.Material(mass=4.0))
        self.assertEqual(sim.material().mass, 4.0)


if __name__ == "__main__":
    unittest.main()
