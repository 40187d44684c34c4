# SPDX-License-Identifier: GPL-3.0-or-later
"""features/sweep.py: DNurbsSweep in a real document (the properties shared with the
swing are tested in test_swing_feature.py)."""

import unittest

import numpy as np

import FreeCAD
import Part

import DNurbsWorkbench as dn
from DNurbsWorkbench.geometry import _paper_figures as figures

from tests.features.test_swing_feature import surface_data
from tests.support.documents import DocumentTestMixin

V = FreeCAD.Vector


def cylinder_error(shape, radius, height):
    """Largest deviation of the tube face from the cylinder of ``radius`` about z, 0 <= z <= height."""
    tube = [f for f in shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0].Surface
    u0, u1, v0, v1 = tube.bounds()
    worst = 0.0
    for u in np.linspace(u0, u1, 41):
        for v in np.linspace(v0, v1, 41):
            p = tube.value(u, v)
            worst = max(worst, abs(np.hypot(p.x, p.y) - radius), max(0.0, -p.z, p.z - height))
    return worst


class TestSweepFeature(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.profile = self.doc.addObject("Part::Feature", "Profile")
        self.profile.Shape = Part.makeCircle(2.0)
        self.trajectory = self.doc.addObject("Part::Line", "Path")
        self.trajectory.X2, self.trajectory.Y2, self.trajectory.Z2 = 0.0, 0.0, 10.0
        self.doc.recompute()

    def test_circle_along_a_line_object_is_a_cylinder(self):
        obj = dn.makeSweep(self.profile, self.trajectory)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(obj.Shape.ShapeType, "Solid")
        self.assertTrue(obj.Shape.isValid())
        self.assertLess(cylinder_error(obj.Shape, 2.0, 10.0), 1e-9)
        self.assertIn("6 x 2 = 12 control points", obj.Status)
        self.assertEqual(obj.Frame, "Rotation-minimizing")

    def test_recomputes_when_the_trajectory_changes(self):
        obj = dn.makeSweep(self.profile, self.trajectory)
        self.trajectory.Z2 = 25.0
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertLess(cylinder_error(obj.Shape, 2.0, 25.0), 1e-9)
        self.assertAlmostEqual(obj.Shape.BoundBox.ZLength, 25.0, delta=1e-9)

    def test_translate_frame_and_surface_only(self):
        obj = dn.makeSweep(self.profile, self.trajectory, Frame="Translate", Solid=False)
        self.assertEqual(obj.Shape.ShapeType, "Face")
        self.assertLess(cylinder_error(obj.Shape, 2.0, 10.0), 1e-9)

    def test_figure4_with_a_surface_spring(self):
        profile, trajectory = figures.figure4()
        p = self.doc.addObject("Part::Feature", "Section")
        p.Shape = profile.toShape()
        t = self.doc.addObject("Part::Feature", "Spine")
        t.Shape = trajectory.toShape()
        obj = dn.makeSweep(p, t, TrajectoryFixed=[0, 4])
        self.assertIn("6 x 5 = 30 control points", obj.Status)
        drawn = obj.Shape.copy()
        face = [f for f in drawn.Faces if isinstance(f.Surface, Part.BSplineSurface)][0]
        target = face.Surface.value(0.25, 0.5) + V(3, 3, 0)
        obj.SpringU, obj.SpringV, obj.SpringTarget, obj.SpringStiffness = [0.25], [0.5], [target], [20.0]
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        bent = [f for f in obj.Shape.Faces if isinstance(f.Surface, Part.BSplineSurface)][0]
        self.assertLess((bent.Surface.value(0.25, 0.5) - target).Length,
                        0.8 * (face.Surface.value(0.25, 0.5) - target).Length)
        self.assertTrue(obj.Shape.isValid())

    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        obj = dn.makeSweep(self.profile, self.trajectory, TrajectoryFixed=[0])
        obj.SpringU, obj.SpringV, obj.SpringTarget, obj.SpringStiffness = [0.0], [1.0], [V(3, 1, 11)], [5.0]
        self.doc.recompute()
        expected, name = surface_data(obj.Shape), obj.Name
        self.save_and_reopen("sweep.FCStd")
        reopened = self.doc.getObject(name)
        reopened.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(surface_data(reopened.Shape), expected)
        self.assertEqual(reopened.Frame, "Rotation-minimizing")

    def test_open_profile_needs_solid_off(self):
        obj = dn.makeSweep(self.profile, self.trajectory)
        self.profile.Shape = Part.Edge(Part.ArcOfCircle(Part.Circle(V(0, 0, 0), V(0, 0, 1), 2.0), 0.0, 3.0))
        self.doc.recompute()
        self.assertFalse(obj.isValid())
        self.assertIn("Sweep: the sweep: the profile Profile is open; a swept solid needs a closed profile",
                      obj.getStatusString())
        obj.Solid = False
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())


if __name__ == "__main__":
    unittest.main()
