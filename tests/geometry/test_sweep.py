# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry.sweep: generalized cylinders of two D-NURBS generators (paper §7.5, Fig. 4).

References: implicit equations (cylinder, torus), volumes by the divergence
theorem on the output face (OpenCASCADE evaluation), the construction's
exactness statement evaluated through OpenCASCADE curves, OpenCASCADE's own
pipe (makePipeShell) as a peer, and finite differences.
"""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import _paper_figures as figures
from DNurbsWorkbench.geometry import sweep as sp
from DNurbsWorkbench.geometry._cross_section_errors import CrossSectionError, GeneratorError
from DNurbsWorkbench.geometry._equilibrium import GeneratorSystem, energy
from DNurbsWorkbench.geometry._frames import transport
from DNurbsWorkbench.geometry._sweep_net import (rigid_deviation, section_distortion, section_frames,
                                                 sweep_net_jacobian, sweep_surface)
from DNurbsWorkbench.geometry.generators import Generator
from tests.geometry.cross_section_checks import finite_difference_jacobian, volume_x_flux

V = FreeCAD.Vector


class TestCylinder(unittest.TestCase):
    """Issue 7: a circle swept along a straight segment is a cylinder to 1e-9."""

    def check_cylinder(self, start, direction, radius, length, frame):
        axis = np.array(direction, float) / np.linalg.norm(direction)
        circle = Part.makeCircle(radius, V(*start), V(*axis))
        segment = Part.makeLine(V(*start), V(*(np.array(start) + length * axis)))
        result = sp.sweep_result(circle, segment, frame=frame)
        s = result.surface
        worst_radius = worst_height = 0.0
        for u in np.linspace(0, 1, 101):
            for v in np.linspace(0, 1, 101):
                d = s.evaluate(u, v) - np.array(start)
                along = d @ axis
                worst_radius = max(worst_radius, abs(np.linalg.norm(d - along * axis) - radius))
                worst_height = max(worst_height, abs(along - length * v))
        self.assertLess(worst_radius, 1e-9)
        self.assertLess(worst_height, 1e-9)
        shape = result.shape
        self.assertTrue(shape.isValid())
        self.assertEqual(len(shape.Faces), 3)  # the tube and two planar caps
        return result

    def test_circle_along_z(self):
        result = self.check_cylinder((0, 0, 0), (0, 0, 1), 2.0, 10.0, "rotation-minimizing")
        tube = [f for f in result.shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0]
        # the caps are normal to z, so the x-flux of the tube is the whole volume
        self.assertAlmostEqual(abs(volume_x_flux(tube)), math.pi * 4.0 * 10.0, delta=1e-9)

    def test_circle_along_a_slanted_segment(self):
        self.check_cylinder((1, -2, 3), (1, 2, 2), 1.5, 7.0, "rotation-minimizing")

    def test_translated_circle(self):
        self.check_cylinder((1, -2, 3), (0, 1, 1), 0.5, 4.0, "translate")


class TestConstruction(unittest.TestCase):

    def setUp(self):
        profile, trajectory = figures.figure4()
        self.profile, self.trajectory = profile, trajectory
        self.result = sp.sweep_result(profile, trajectory)

    def test_figure4_has_30_control_points(self):
        s = self.result.surface
        self.assertEqual(s.counts, (6, 5))
        self.assertTrue(s.periodic_u)
        self.assertFalse(s.periodic_v)
        self.assertTrue(self.result.shape.isValid())
        self.assertEqual(len(self.result.shape.Faces), 3)

    def test_every_section_is_the_profile_mapped_by_the_blended_frame(self):
        """S(u, v) = T(v) + F(v)(P(u) - c), F(v) = Σ R_j(v) M_j: evaluated through
        OpenCASCADE (F(v) x is the trajectory's NURBS with poles M_j x at v)."""
        M = section_frames(self.result.trajectory, "rotation-minimizing")
        T = self.trajectory
        c = np.array(T.value(T.FirstParameter))
        weights = T.getWeights()
        for su in (0.0, 0.3, 0.85):
            u = self.profile.FirstParameter + su * (self.profile.LastParameter - self.profile.FirstParameter)
            arm = np.array(self.profile.value(u)) - c
            carrier = T.copy()
            for j, m in enumerate(M):
                carrier.setPole(j + 1, V(*(m @ arm)), weights[j])
            for sv in (0.0, 0.2, 0.5, 0.93, 1.0):
                v = T.FirstParameter + sv * (T.LastParameter - T.FirstParameter)
                expected = np.array(T.value(v)) + np.array(carrier.value(v))
                np.testing.assert_allclose(self.result.surface.evaluate(su, sv), expected, atol=1e-12)

    def test_first_section_is_the_drawn_profile(self):
        for u in np.linspace(0, 1, 13):
            x = self.profile.value(self.profile.FirstParameter + u * (self.profile.LastParameter -
                                                                     self.profile.FirstParameter))
            np.testing.assert_allclose(self.result.surface.evaluate(u, 0.0), tuple(x), atol=1e-12)

    def test_close_to_the_rigid_sweep_and_to_opencascade_pipe(self):
        self.assertLess(section_distortion(self.result.trajectory, "rotation-minimizing"), 0.02)
        reach = 2.0  # the profile's radius
        self.assertLess(rigid_deviation(self.result.profile, self.result.trajectory,
                                        "rotation-minimizing"), 0.02 * reach)
        pipe = Part.Wire([self.trajectory.toShape()]).makePipeShell(
            [Part.Wire([self.profile.toShape()])], False, False).Faces[0]
        worst = max(Part.Vertex(V(*self.result.surface.evaluate(u, v))).distToShape(pipe)[0]
                    for u in np.linspace(0, 1, 13) for v in np.linspace(0, 1, 13))
        self.assertLess(worst, 0.01 * reach)

    def test_circle_along_a_circle_is_exactly_a_torus(self):
        # the rotation-minimizing frame of a circle lies in the span of its rational basis
        result = sp.sweep_result(Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0)), Part.makeCircle(3.0))
        worst = max(abs(math.hypot(math.hypot(x, y) - 3.0, z) - 1.0)
                    for x, y, z in (result.surface.evaluate(u, v) for u in np.linspace(0, 1, 61)
                                    for v in np.linspace(0, 1, 61)))
        self.assertLess(worst, 1e-9)
        self.assertEqual(len(result.shape.Faces), 1)  # closed both ways: no caps
        self.assertAlmostEqual(abs(volume_x_flux(result.shape.Faces[0])), 6 * math.pi ** 2, delta=1e-9)


class TestFrames(unittest.TestCase):

    def test_planar_trajectory_keeps_its_plane_normal(self):
        _, trajectory = figures.figure6()  # a closed curve in the XY plane
        grid, R = transport(solver.Curve.from_part(trajectory))
        np.testing.assert_allclose(R @ np.array([0, 0, 1.0]), np.tile([0, 0, 1.0], (len(grid), 1)),
                                   atol=1e-12)

    def test_frames_are_rotations_without_twist(self):
        _, trajectory = figures.figure4()
        curve = solver.Curve.from_part(trajectory)
        grid, R = transport(curve)
        np.testing.assert_allclose(np.einsum("gba,gbc->gac", R, R), np.tile(np.eye(3), (len(grid), 1, 1)),
                                   atol=1e-12)
        np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
        # carried frames: t follows the curve; r turns only toward t (no spin about t)
        t = np.array([curve.derivatives(v, order=1)[1] for v in grid])
        t /= np.linalg.norm(t, axis=1)[:, None]
        np.testing.assert_allclose(np.einsum("gab,b->ga", R, t[0]), t, atol=1e-12)
        r0 = np.cross(t[0], [1.0, 0, 0])
        r0 /= np.linalg.norm(r0)
        r = np.einsum("gab,b->ga", R, r0)
        b = np.cross(t, r)
        spin = np.sum(np.diff(r, axis=0) * 0.5 * (b[1:] + b[:-1]), axis=1)
        turn = np.linalg.norm(np.diff(r, axis=0), axis=1)
        self.assertLess(np.max(np.abs(spin)), 1e-4 * np.max(turn))

    def test_closed_space_trajectory_frames_close_up(self):
        knot = figures.periodic_cubic([(4, 0, 0), (1, 3, 2), (-3, 2, -1), (-3, -2, 1), (1, -3, -2)])
        curve = solver.Curve.from_part(knot)
        grid, R = transport(curve)
        np.testing.assert_allclose(R[-1], R[0], atol=1e-12)
        start = knot.value(knot.FirstParameter)
        shape = sp.sweep(Part.makeCircle(0.3, start, knot.tangent(knot.FirstParameter)[0]), knot)
        self.assertTrue(shape.isValid())
        self.assertEqual(len(shape.Faces), 1)


class TestChainRule(unittest.TestCase):

    def check(self, frame):
        profile, trajectory = figures.figure4()
        curves = [solver.Curve.from_part(c) for c in (profile, trajectory)]
        rng = np.random.RandomState(7)
        for c in curves:
            p = c.p.reshape(-1, 4)
            p[:, 3] = rng.uniform(0.7, 1.4, len(p))
            c.p = p.ravel()
        nP = curves[0].ncp

        def net(p):
            P, T = (c.copy() for c in curves)
            P.p, T.p = p[:4 * nP], p[4 * nP:]
            return sweep_surface(P, T, frame).p

        p = np.concatenate([c.p for c in curves])
        D = sweep_net_jacobian(*curves, frame=frame)
        numeric = finite_difference_jacobian(net, p, np.full(p.size, 1e-5))
        np.testing.assert_allclose(D, numeric, atol=2e-6 * np.max(np.abs(numeric)))
        frozen = sweep_net_jacobian(*curves, frame=frame, weights=False)
        position_columns = [m for m in range(p.size) if m % 4 != 3]
        np.testing.assert_allclose(frozen[:, position_columns], D[:, position_columns], atol=1e-12)

    def test_rotation_minimizing(self):
        self.check("rotation-minimizing")

    def test_translate(self):
        self.check("translate")


class TestSurfaceSprings(unittest.TestCase):
    """Issue 7: a surface spring moves the generators so that the spring gets shorter."""

    def generators(self):
        profile, trajectory = figures.figure4()
        return Generator(profile, "profile"), Generator(trajectory, "trajectory").fix_ends()

    def outward_spring(self, u, v, distance, stiffness):
        """A spring from (u, v) to the point ``distance`` mm out along the drawn normal."""
        drawn = sp.sweep_result(*figures.figure4()).surface
        return (u, v, drawn.evaluate(u, v) + distance * drawn.normal(u, v), stiffness)

    def test_spring_gets_shorter_and_both_generators_follow(self):
        profile, trajectory = self.generators()
        spring = self.outward_spring(0.25, 0.5, 1.5, 20.0)
        result = sp.sweep_result(profile, trajectory, springs=[spring])
        before, after = result.report["surface_gaps_before"][0], result.report["surface_gaps_after"][0]
        self.assertLess(after, 0.7 * before)
        for new, old in ((result.profile, profile), (result.trajectory, trajectory)):
            self.assertGreater(np.max(np.abs(new.poles - old.curve.poles)), 1e-3)
        np.testing.assert_allclose(result.trajectory.poles[[0, -1]], trajectory.curve.poles[[0, -1]], atol=1e-12)
        self.assertTrue(result.shape.isValid())

    def test_equilibrium_is_a_stationary_point_of_the_energy(self):
        profile, trajectory = self.generators()
        profile.add_spring(0.5, (-2.5, 0.5, 0.0), 1.0)
        springs = [self.outward_spring(0.25, 0.5, 1.5, 0.5), self.outward_spring(0.7, 0.9, -0.5, 1.0)]
        result = sp.sweep_result(profile, trajectory, springs=springs)
        system = GeneratorSystem(sp.SweepBuilder(), profile, trajectory)
        q = system.admissible(np.concatenate([result.profile.p, result.trajectory.p]))

        def energy_of(x):
            return np.array([energy(system, system.G @ x + system.q0, springs)])

        gradient = finite_difference_jacobian(energy_of, q, np.full(q.size, 1e-5))[0]
        pull = max(k * g for (_, _, _, k), g in zip(springs, result.report["surface_gaps_after"]))
        self.assertLess(np.max(np.abs(gradient)), 1e-5 * pull)
        self.assertLess(result.report["generator_gaps_after"][0][0], result.report["generator_gaps_before"][0][0])

    def test_rest_none_is_the_papers_energy(self):
        # without a rest shape, tension pulls the trajectory (held at its ends) to its chord
        profile, trajectory = self.generators()
        profile.fix(range(profile.curve.ncp))
        result = sp.sweep_result(profile, trajectory, rest="none", solid=False)
        chord = trajectory.curve.poles[[0, -1]]
        mid = result.trajectory.evaluate(0.5)
        direction = (chord[1] - chord[0]) / np.linalg.norm(chord[1] - chord[0])
        offset = mid - chord[0]
        self.assertLess(np.linalg.norm(offset - (offset @ direction) * direction), 1e-6)


class TestBadGenerators(unittest.TestCase):
    """Issue 7: bad generators raise clear errors."""

    def assert_refused(self, error, fragment, *args, **kwargs):
        with self.assertRaises(error) as ctx:
            sp.sweep(*args, **kwargs)
        self.assertIn(fragment, str(ctx.exception))
        self.assertIsInstance(ctx.exception, ValueError)

    def test_open_profile_for_a_solid(self):
        arc = Part.Edge(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 1.0), 0.0, 3.0))
        line = Part.makeLine(V(0, 0, 0), V(0, 0, 5))
        self.assert_refused(GeneratorError, "the profile is open; a swept solid needs a closed profile",
                            arc, line)
        self.assertEqual(sp.sweep(arc, line, solid=False).ShapeType, "Face")

    def test_self_intersecting_profile(self):
        eight = figures.periodic_cubic([(-2, -1, 0), (2, 1, 0), (2, -1, 0), (-2, 1, 0)])
        self.assert_refused(GeneratorError, "the profile crosses itself", eight,
                            Part.makeLine(V(0, 0, 0), V(0, 0, 5)))

    def test_zero_length_trajectory_edge(self):
        dot = Part.BSplineCurve()
        dot.buildFromPolesMultsKnots([V(0, 0, 5)] * 2, [2, 2], [0, 1], False, 1)
        self.assert_refused(GeneratorError, "has zero length", Part.makeCircle(1.0),
                            [Part.makeLine(V(0, 0, 0), V(0, 0, 5)), dot.toShape()])

    def test_non_planar_profile_cannot_be_capped(self):
        saddle = figures.periodic_cubic([(1, 0, 0), (0, 1, 0.5), (-1, 0, 0), (0, -1, 0.5)])
        self.assert_refused(GeneratorError, "is not planar", saddle, Part.makeLine(V(0, 0, 0), V(0, 0, 5)))

    def test_trajectory_bending_tighter_than_the_profile(self):
        tight = Part.Edge(Part.ArcOfCircle(Part.Circle(V(1, 0, 0), V(0, 1, 0), 1.0), 0.0, 2.0))
        start = tight.valueAt(tight.FirstParameter)
        tangent = tight.tangentAt(tight.FirstParameter)
        self.assert_refused(GeneratorError, "the sweep folds onto itself",
                            Part.makeCircle(1.5, start, tangent), tight)

    def test_bad_frame(self):
        self.assert_refused(CrossSectionError, "frame must be one of", Part.makeCircle(1.0),
                            Part.makeLine(V(0, 0, 0), V(0, 0, 5)), frame="frenet")


if __name__ == "__main__":
    unittest.main()
