# SPDX-License-Identifier: GPL-3.0-or-later
"""features/swing.py and the shared cross-section feature: DNurbsSwing in a real document.

Geometry is checked against the torus's implicit equation; persistence by
saving, closing, reopening and recomputing; errors through a recompute (the
feature invalid, its status naming the problem, the last good shape kept).
"""

import math
import unittest

import numpy as np

import FreeCAD
import Part

import DNurbsWorkbench as dn
from DNurbsWorkbench.geometry import _paper_figures as figures

from tests.support.documents import DocumentTestMixin, saved_python_states

V = FreeCAD.Vector


def surface_data(shape):
    """Exact tuples of the B-spline face's poles, weights, knots, multiplicities, degrees."""
    s = [f for f in shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0].Surface
    return (tuple(tuple((p.x, p.y, p.z) for p in row) for row in s.getPoles()),
            tuple(tuple(row) for row in s.getWeights()), tuple(s.getUKnots()), tuple(s.getVKnots()),
            tuple(s.getUMultiplicities()), tuple(s.getVMultiplicities()), s.UDegree, s.VDegree,
            s.isUPeriodic(), s.isVPeriodic())


def torus_error(shape, R, r):
    s = shape.Faces[0].Surface
    u0, u1, v0, v1 = s.bounds()
    worst = 0.0
    for u in np.linspace(u0, u1, 41):
        for v in np.linspace(v0, v1, 41):
            p = s.value(u, v)
            worst = max(worst, abs(math.hypot(math.hypot(p.x, p.y) - R, p.z) - r))
    return worst


class SwingTestCase(DocumentTestMixin, unittest.TestCase):

    def add_curve(self, name, shape):
        obj = self.doc.addObject("Part::Feature", name)
        obj.Shape = shape
        return obj

    def setUp(self):
        super().setUp()
        self.profile = self.add_curve("Profile", Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0)))
        self.trajectory = self.add_curve("Trajectory", Part.makeCircle(1.0))
        self.doc.recompute()


class TestSwingFeature(SwingTestCase):

    def test_makes_the_torus_solid(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(obj.Shape.ShapeType, "Solid")
        self.assertTrue(obj.Shape.isValid())
        self.assertLess(torus_error(obj.Shape, 3.0, 1.0), 1e-9)
        self.assertIn("6 x 6 = 36 control points", obj.Status)
        self.assertEqual(obj.getEditorMode("Status"), ["ReadOnly"])

    def test_recomputes_when_a_generator_edge_changes(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        self.profile.Shape = Part.makeCircle(1.5, V(4, 0, 0), V(0, 1, 0))
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertLess(torus_error(obj.Shape, 4.0, 1.5), 1e-9)

    def test_named_edges_of_a_larger_shape(self):
        both = self.add_curve("Both", Part.Compound([Part.makeCircle(1.0),
                                                     Part.makeCircle(0.5, V(2, 0, 0), V(0, 1, 0))]))
        self.doc.recompute()
        obj = dn.makeSwing((both, ["Edge2"]), (both, "Edge1"))
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertLess(torus_error(obj.Shape, 2.0, 0.5), 1e-9)

    def test_surface_spring_properties_pull_the_surface(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        obj.TrajectoryHeldU = [0.0, 0.5]
        obj.SpringU, obj.SpringV = [0.0], [0.25]
        obj.SpringTarget, obj.SpringStiffness = [V(0, 5.5, 0.3)], [4.0]
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIn("equilibrium after", obj.Status)
        gap = obj.Shape.Faces[0].Surface.value(0.0, 0.25)  # u, v in [0, 1] on the output face
        self.assertLess((gap - V(0, 5.5, 0.3)).Length, 0.8 * (V(0, 4, 0) - V(0, 5.5, 0.3)).Length)
        self.assertTrue(obj.Shape.isValid())

    def test_generator_springs_pull_the_generator(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        obj.ProfileFixed = [0, 1, 2]
        obj.ProfileSpringU, obj.ProfileSpringTarget, obj.ProfileSpringStiffness = [0.5], [V(5, 0, 0)], [5.0]
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertGreater(torus_error(obj.Shape, 3.0, 1.0), 0.1)  # no longer the torus
        self.assertIn("largest spring gap", obj.Status)

    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        obj.TrajectoryHeldU = [0.0, 0.5]
        obj.SpringU, obj.SpringV = [0.0], [0.25]
        obj.SpringTarget, obj.SpringStiffness = [V(0, 5.5, 0.3)], [4.0]
        obj.Alpha = 1.25
        self.doc.recompute()
        expected = surface_data(obj.Shape)
        name = obj.Name
        path = self.save_and_reopen("swing.FCStd")
        reopened = self.doc.getObject(name)
        # as saved: FreeCAD's text BRep keeps ~16 digits of the (not short decimal) poles
        saved = surface_data(reopened.Shape)
        np.testing.assert_allclose(np.array(saved[0]), np.array(expected[0]), rtol=1e-14, atol=1e-14)
        self.assertEqual(saved[2:], expected[2:])
        reopened.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(surface_data(reopened.Shape), expected)  # as recomputed
        state = saved_python_states(path)[(name, "Proxy")]
        self.assertEqual(state["class"], "DNurbsSwing")

    def test_figure6_wine_glass(self):
        profile, trajectory = figures.figure6()
        obj = dn.makeSwing(self.add_curve("Glass", profile.toShape()), self.add_curve("Rim", trajectory.toShape()))
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIn("5 x 7 = 35 control points", obj.Status)
        self.assertEqual(len(obj.Shape.Faces), 3)

    def test_axes_put_the_swing_elsewhere(self):
        axes = FreeCAD.Placement(V(0, 0, 10), FreeCAD.Rotation(V(1, 0, 0), 90))
        self.profile.Shape = Part.makeCircle(1.0, axes.multVec(V(3, 0, 0)), axes.Rotation.multVec(V(0, 1, 0)))
        self.trajectory.Shape = Part.makeCircle(1.0, axes.Base, axes.Rotation.multVec(V(0, 0, 1)))
        obj = dn.makeSwing(self.profile, self.trajectory, Axes=axes)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        local = obj.Shape.copy()
        local.transformShape(axes.inverse().toMatrix(), True)
        self.assertLess(torus_error(local, 3.0, 1.0), 1e-9)


class TestSwingErrors(SwingTestCase):

    def test_open_generators_for_a_solid(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        good = surface_data(obj.Shape)
        self.profile.Shape = Part.makeLine(V(1, 0, 0), V(2, 0, 3))
        self.trajectory.Shape = Part.Edge(Part.ArcOfCircle(Part.Circle(), 0.0, 2.0))
        self.assert_fails_with(obj, "Swing: the swing: the trajectory Trajectory is open")
        self.assertEqual(surface_data(obj.Shape), good)  # the last good shape stays
        obj.Solid = False
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(obj.Shape.ShapeType, "Face")

    def test_self_intersecting_profile(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        eight = figures.periodic_cubic([(3, 0, 0), (5, 0, 2), (3, 0, 4), (5, 0, 4), (3, 0, 2), (5, 0, 0)])
        self.profile.Shape = eight.toShape()
        self.assert_fails_with(obj, "profile Profile crosses itself")

    def test_zero_length_edge(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        dot = Part.BSplineCurve()
        dot.buildFromPolesMultsKnots([V(3, 0, 0)] * 4, [4, 4], [0, 1], False, 3)
        self.profile.Shape = dot.toShape()
        self.assert_fails_with(obj, "has zero length")

    def test_missing_edge(self):
        obj = dn.makeSwing((self.profile, ["Edge1"]), self.trajectory)
        obj.Profile = [(self.profile, ("Edge4",))]
        self.assert_fails_with(obj, "Profile has no Edge4 (it has 1 edges")

    def test_bad_numbers_and_lists(self):
        obj = dn.makeSwing(self.profile, self.trajectory)
        obj.ProfileTension = -1.0
        self.assert_fails_with(obj, "ProfileTension must be >= 0")
        obj.ProfileTension = 1.0
        obj.SpringU = [0.1, 0.2]
        self.assert_fails_with(obj, "the spring lists must have one entry per spring")
        obj.SpringU = []
        obj.TrajectoryFixed = [42]
        self.assert_fails_with(obj, "control point 42 does not exist")
        obj.TrajectoryFixed = []
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())

    def test_make_refuses_bad_arguments_before_creating_anything(self):
        count = len(self.doc.Objects)
        with self.assertRaises(ValueError):
            dn.makeSwing(None, self.trajectory)
        with self.assertRaises(ValueError):
            dn.makeSwing(self.profile, self.trajectory, NoSuchProperty=3)
        self.assertEqual(len(self.doc.Objects), count)


if __name__ == "__main__":
    unittest.main()
