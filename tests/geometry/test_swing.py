# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry.swing: Piegl's swung surface of two D-NURBS generators (paper §7.5, Figs. 5, 6).

References: the torus's implicit equation, Pappus-type volumes computed from
the input curves by quadrature (OpenCASCADE evaluation), the solid's volume by
the divergence theorem on the output face, finite differences of the net and
of the energy. None goes through the code under test.
"""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import _paper_figures as figures
from DNurbsWorkbench.geometry import swing as sw
from DNurbsWorkbench.geometry._cross_section_errors import CrossSectionError, GeneratorError
from DNurbsWorkbench.geometry._equilibrium import GeneratorSystem, energy
from DNurbsWorkbench.geometry._swing_net import swing_net_jacobian, swing_surface
from DNurbsWorkbench.geometry.generators import Generator
from tests.geometry.cross_section_checks import (curve_quadrature, enclosed_area_xy,
                                                 finite_difference_jacobian, volume_x_flux)

V = FreeCAD.Vector


def torus_generators(R, r):
    return Part.makeCircle(r, V(R, 0, 0), V(0, 1, 0)), Part.makeCircle(1.0, V(0, 0, 0), V(0, 0, 1))


def swing_volume(profile_curve, trajectory_curve, alpha=1.0):
    """α² A(T) |∫ P_x² dP_z|: the horizontal section at P_z(u) is α P_x(u) T, of area
    α² P_x² A(T) (profiles monotonic in z, or closed ones: Pappus). ``trajectory_curve``
    is a B-spline, or a number: the area it encloses."""
    if isinstance(trajectory_curve, float):
        area = trajectory_curve
    else:
        area = abs(enclosed_area_xy(trajectory_curve))
    return alpha ** 2 * area * abs(curve_quadrature(profile_curve, lambda x, d: x[0] ** 2 * d[2]))


class TestTorus(unittest.TestCase):
    """Issue 7: the swing of a circle (centre (R, 0, 0), radius r, XZ plane) on the unit
    circle is the torus (R, r) to 1e-9 over the whole surface."""

    def check_torus(self, R, r):
        result = sw.swing_result(*torus_generators(R, r))
        s = result.surface
        worst = 0.0
        tube, around = [], []
        for u in np.linspace(0, 1, 121):
            for v in np.linspace(0, 1, 121):
                x, y, z = s.evaluate(u, v)
                rho = math.hypot(x, y)
                worst = max(worst, abs(math.hypot(rho - R, z) - r))
        self.assertLess(worst, 1e-9)
        # the whole torus: each isocurve turns once around the tube and around the axis
        for v in (0.0, 0.37):
            pts = np.array([s.evaluate(u, v) for u in np.linspace(0, 1, 721)])
            angle = np.unwrap(np.arctan2(pts[:, 2], np.hypot(pts[:, 0], pts[:, 1]) - R))
            tube.append(abs(angle[-1] - angle[0]))
        for u in (0.0, 0.61):
            pts = np.array([s.evaluate(u, v) for v in np.linspace(0, 1, 721)])
            angle = np.unwrap(np.arctan2(pts[:, 1], pts[:, 0]))
            around.append(abs(angle[-1] - angle[0]))
        np.testing.assert_allclose(tube + around, 2 * math.pi, rtol=1e-12)
        # the output face is the same surface (exact conversion) and closes into a solid
        shape = result.shape
        self.assertEqual(shape.ShapeType, "Solid")
        self.assertTrue(shape.isValid())
        face = shape.Faces[0]
        self.assertIsInstance(face.Surface, Part.BSplineSurface)
        for u, v in ((0.1, 0.2), (0.5, 0.9), (0.77, 0.03)):
            self.assertLess((face.Surface.value(u, v) - V(*s.evaluate(u, v))).Length, 1e-12)
        self.assertAlmostEqual(abs(volume_x_flux(face)), 2 * math.pi ** 2 * R * r * r,
                               delta=1e-9 * R * r * r)

    def test_torus_3_1(self):
        self.check_torus(3.0, 1.0)

    def test_torus_5_2(self):
        self.check_torus(5.0, 2.0)

    def test_alpha_scales_the_trajectory(self):
        s = sw.swing_result(*torus_generators(3.0, 1.0), alpha=2.0).surface
        for u, v in ((0.1, 0.2), (0.6, 0.7)):
            x, y, z = s.evaluate(u, v)
            self.assertAlmostEqual(math.hypot(math.hypot(x, y) / 2.0 - 3.0, z), 1.0, delta=1e-12)


class TestPaperFigures(unittest.TestCase):

    def test_figure5_torus_of_two_closed_cubics_has_49_control_points(self):
        profile, trajectory = figures.figure5()
        result = sw.swing_result(profile, trajectory)
        self.assertEqual(result.surface.counts, (7, 7))
        self.assertEqual((result.surface.degree_u, result.surface.degree_v), (3, 3))
        self.assertTrue(result.surface.periodic_u and result.surface.periodic_v)
        shape = result.shape
        self.assertTrue(shape.isValid())
        self.assertEqual(len(shape.Faces), 1)  # closes on itself: no caps
        self.assertAlmostEqual(abs(volume_x_flux(shape.Faces[0])), swing_volume(profile, trajectory),
                               delta=1e-9 * shape.Volume)

    def test_figure6_wine_glass_has_35_control_points_and_two_caps(self):
        profile, trajectory = figures.figure6()
        result = sw.swing_result(profile, trajectory)
        self.assertEqual(result.surface.counts, (5, 7))
        shape = result.shape
        self.assertTrue(shape.isValid())
        self.assertEqual(shape.ShapeType, "Solid")
        caps = [f for f in shape.Faces if isinstance(f.Surface, Part.Plane)]
        self.assertEqual(len(caps), 2)
        heights = sorted(round(f.CenterOfMass.z, 9) for f in caps)
        self.assertEqual(heights, [0.0, 12.0])
        lateral = [f for f in shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0]
        # caps are horizontal: the x-flux of the lateral face is the whole volume
        self.assertAlmostEqual(abs(volume_x_flux(lateral)), swing_volume(profile, trajectory),
                               delta=1e-9 * shape.Volume)

    def test_profile_ending_on_the_axis_needs_no_cap(self):
        c = Part.BSplineCurve()
        c.buildFromPolesMultsKnots([V(0, 0, 0), V(2, 0, 0), V(2, 0, 3), V(0, 0, 3)], [4, 4], [0, 1],
                                   False, 3)
        shape = sw.swing(c, Part.makeCircle(1.0))
        self.assertTrue(shape.isValid())
        self.assertEqual(len(shape.Faces), 1)
        self.assertAlmostEqual(abs(volume_x_flux(shape.Faces[0])),
                               swing_volume(c, math.pi), delta=1e-9)


class TestChainRule(unittest.TestCase):

    def setUp(self):
        profile, trajectory = figures.figure6()
        rng = np.random.RandomState(4)
        self.curves = [solver.Curve.from_part(c) for c in (profile, trajectory)]
        for c in self.curves:  # rational, off-plane values: D must hold for any state
            p = c.p.reshape(-1, 4)
            p[:, 3] = rng.uniform(0.6, 1.6, len(p))
            p[:, :3] += rng.normal(scale=0.1, size=(len(p), 3))
            c.p = p.ravel()

    def net(self, p):
        nP = self.curves[0].ncp
        P, T = (c.copy() for c in self.curves)
        P.p, T.p = p[:4 * nP], p[4 * nP:]
        return swing_surface(P, T, alpha=1.3).p

    def test_net_jacobian_matches_finite_differences(self):
        p = np.concatenate([c.p for c in self.curves])
        D = swing_net_jacobian(*self.curves, alpha=1.3)
        numeric = finite_difference_jacobian(self.net, p, np.full(p.size, 1e-6))
        self.assertEqual(D.shape, (4 * 5 * 7, 4 * (5 + 7)))
        np.testing.assert_allclose(D, numeric, atol=1e-8)


class TestSurfaceSprings(unittest.TestCase):
    """Issue 7: a surface spring moves the generators so that the spring gets shorter."""

    def generators(self):
        profile, trajectory = (Generator(c, name) for c, name in
                               zip(torus_generators(3.0, 1.0), ("profile", "trajectory")))
        trajectory.hold_point(0.0).hold_point(0.5)  # keep the torus from sliding away
        return profile, trajectory

    def test_spring_gets_shorter_and_generators_follow(self):
        profile, trajectory = self.generators()
        spring = (0.0, 0.25, (0.0, 5.5, 0.3), 4.0)
        result = sw.swing_result(profile, trajectory, springs=[spring])
        before, after = result.report["surface_gaps_before"][0], result.report["surface_gaps_after"][0]
        self.assertGreater(before, 1.0)
        self.assertLess(after, 0.8 * before)
        moved = [np.max(np.abs(new.poles - old.curve.poles))
                 for new, old in ((result.profile, profile), (result.trajectory, trajectory))]
        self.assertGreater(min(moved), 1e-3)  # both generators follow
        self.assertLess(np.max(np.abs(result.profile.poles[:, 1])), 1e-12)      # XZ plane kept
        self.assertLess(np.max(np.abs(result.trajectory.poles[:, 2])), 1e-12)   # XY plane kept
        np.testing.assert_allclose(result.trajectory.evaluate(0.5), trajectory.curve.evaluate(0.5),
                                   atol=1e-9)
        # the surface is the exact swing of the deformed generators
        exact = swing_surface(result.profile, result.trajectory)
        np.testing.assert_array_equal(exact.p, result.surface.p)
        self.assertTrue(result.shape.isValid())

    def test_equilibrium_is_a_stationary_point_of_the_energy(self):
        profile, trajectory = self.generators()
        springs = [(0.0, 0.25, np.array([0.0, 5.5, 0.3]), 4.0),
                   (0.4, 0.8, np.array([1.0, -2.0, 2.0]), 1.0)]
        result = sw.swing_result(profile, trajectory, springs=springs)
        system = GeneratorSystem(sw.SwingBuilder(), profile, trajectory)
        p = np.concatenate([result.profile.p, result.trajectory.p])
        q = system.admissible(p)
        self.assertLess(np.linalg.norm(system.G @ q + system.q0 - p), 1e-9)  # admissible
        h = 1e-5

        def energy_of(x):
            return np.array([energy(system, system.G @ x + system.q0, springs)])

        gradient = finite_difference_jacobian(energy_of, q, np.full(q.size, h))[0]
        pull = max(s[3] * g for s, g in zip(springs, result.report["surface_gaps_after"]))
        self.assertLess(np.max(np.abs(gradient)), 1e-6 * pull)

    def test_dynamic_simulation_settles_at_the_static_equilibrium(self):
        profile, trajectory = self.generators()
        spring = (0.0, 0.25, (0.0, 5.5, 0.3), 4.0)
        static = sw.swing_result(profile, trajectory, springs=[spring])
        sim = sw.swing_simulation(profile, trajectory, dt=0.05)
        handle = sim.add_surface_spring(*spring)
        first = sim.surface_gaps()[handle]
        sim.step(5)
        self.assertLess(sim.surface_gaps()[handle], first)  # pulled right away
        outcome = sim.relax(tol=1e-11)
        self.assertTrue(outcome["converged"], outcome)
        np.testing.assert_allclose(sim.surface.p, static.surface.p, atol=1e-7)
        sim.remove_surface_spring(handle)
        with self.assertRaises(CrossSectionError):
            sim.remove_surface_spring(handle)

    def test_free_generators_without_springs_stay_as_drawn(self):
        profile, trajectory = figures.figure6()
        plain = sw.swing_result(profile, trajectory)
        held = Generator(profile, "profile").fix([0])
        relaxed = sw.swing_result(held, trajectory)
        self.assertEqual(relaxed.report["iterations"] > 0, True)
        np.testing.assert_allclose(relaxed.surface.p, plain.surface.p, atol=1e-12)


class TestFrame(unittest.TestCase):

    def test_swing_in_a_placed_frame_is_the_moved_swing(self):
        frame = FreeCAD.Placement(V(10, -4, 7), FreeCAD.Rotation(V(1, 2, 3), 40))
        profile, trajectory = figures.figure6()
        local = sw.swing_result(profile, trajectory).surface
        moved_profile, moved_trajectory = profile.copy(), trajectory.copy()
        moved_profile.transform(frame.toMatrix())
        moved_trajectory.transform(frame.toMatrix())
        placed = sw.swing_result(moved_profile, moved_trajectory, frame=frame)
        for u, v in ((0.1, 0.3), (0.5, 0.5), (0.9, 0.05)):
            expected = frame.multVec(V(*local.evaluate(u, v)))
            self.assertLess((V(*placed.surface.evaluate(u, v)) - expected).Length, 1e-10)
        self.assertTrue(placed.shape.isValid())
        # OpenCASCADE's volume integration of rational faces is good to ~1e-5 only
        self.assertAlmostEqual(placed.shape.Volume, sw.swing(profile, trajectory).Volume,
                               delta=1e-5 * placed.shape.Volume)


class TestBadGenerators(unittest.TestCase):
    """Issue 7: bad generators raise clear errors."""

    def assert_refused(self, error, fragment, *args, **kwargs):
        with self.assertRaises(error) as ctx:
            sw.swing(*args, **kwargs)
        self.assertIn(fragment, str(ctx.exception))
        self.assertIsInstance(ctx.exception, ValueError)

    def test_open_trajectory_where_a_closed_one_is_needed(self):
        profile, _ = figures.figure6()
        arc = Part.Edge(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 1.0), 0.0, 3.0))
        self.assert_refused(GeneratorError, "the trajectory is open; with an open profile a swung "
                            "solid needs a closed trajectory", profile, arc)
        face = sw.swing(profile, arc, solid=False)  # an open surface is fine
        self.assertEqual(face.ShapeType, "Face")
        self.assertTrue(face.isValid())

    def test_self_intersecting_profile(self):
        eight = Part.BSplineCurve()
        eight.buildFromPolesMultsKnots([V(3, 0, 0), V(5, 0, 2), V(3, 0, 4), V(5, 0, 4), V(3, 0, 2),
                                        V(5, 0, 0)], [1] * 7, list(range(7)), True, 3)
        self.assert_refused(GeneratorError, "the profile crosses itself", eight, Part.makeCircle(1.0))

    def test_profile_across_the_axis(self):
        self.assert_refused(GeneratorError, "crosses the axis", Part.makeCircle(1.0, V(0.5, 0, 0), V(0, 1, 0)),
                            Part.makeCircle(1.0))

    def test_profile_out_of_its_plane(self):
        self.assert_refused(GeneratorError, "must lie in the XZ plane (y = 0)",
                            Part.makeCircle(1.0, V(3, 2, 0), V(0, 1, 0)), Part.makeCircle(1.0))

    def test_trajectory_out_of_its_plane(self):
        self.assert_refused(GeneratorError, "must lie in the XY plane (z = 0)",
                            Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0)), Part.makeCircle(1.0, V(0, 0, 1)))

    def test_trajectory_not_around_the_axis_with_a_closed_profile(self):
        self.assert_refused(GeneratorError, "the swing cuts itself",
                            Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0)), Part.makeCircle(1.0, V(4, 0, 0)))

    def test_such_a_trajectory_with_a_rising_profile_is_fine(self):
        riser = Part.makeLine(V(1, 0, 0), V(2, 0, 5))
        shape = sw.swing(riser, Part.makeCircle(1.0, V(4, 0, 0)))
        self.assertTrue(shape.isValid())

    def test_zero_length_profile(self):
        dot = Part.BSplineCurve()
        dot.buildFromPolesMultsKnots([V(3, 0, 0)] * 4, [4, 4], [0, 1], False, 3)
        self.assert_refused(GeneratorError, "profile has zero length", dot, Part.makeCircle(1.0))

    def test_bad_springs_and_alpha(self):
        profile, trajectory = torus_generators(3.0, 1.0)
        self.assert_refused(CrossSectionError, "surface spring 1 must be", profile, trajectory,
                            springs=[(0.1, 0.2)])
        self.assert_refused(CrossSectionError, "alpha must be finite and not 0", profile, trajectory,
                            alpha=0.0)
        arc = Part.Edge(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 1.0), 0.0, 3.0))
        self.assert_refused(CrossSectionError, "v = 1.5 lies outside", profile, arc, solid=True,
                            springs=[(0.1, 1.5, (0, 0, 0), 1.0)])


if __name__ == "__main__":
    unittest.main()
