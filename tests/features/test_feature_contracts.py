# SPDX-License-Identifier: GPL-3.0-or-later
"""Every feature against what a FreeCAD user expects (tests/support/feature_contract.py):
save -> reopen -> recompute, older files, undo/redo, bad input (too large, NaN, a
missing sub-element, a deleted input) and units and tooltips of the properties.

One small class per feature: how to make it, one edit that changes its shape and
the bad inputs with the words their messages must hold.
"""

import math
import unittest

import FreeCAD
import Part
import Points

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples
from DNurbsWorkbench.geometry import _fit_samples as fit_samples
from DNurbsWorkbench.geometry.trim_fig1 import flat_patch

from tests.support.feature_contract import FeatureContractMixin, delete_object

V = FreeCAD.Vector
NAN = math.nan


def missing_sub_element(link, sub):
    """A bad input: the link ``link`` names ``sub``, which its object does not have."""
    def relink(test, obj):
        setattr(obj, link, (getattr(obj, link)[0], [sub]))
    return relink


class TestRoundContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Box", "Length", 30.0)
    edit = ("Radius", 2.0)
    bad_inputs = (("Radius", 25.0, "radius 25 mm exceeds"),
                  ("Radius", NAN, "radius must be positive"),
                  ("Tension", NAN, "tension"),
                  ("Fullness", NAN, "fullness"),
                  ("Setback", NAN, "setback"),
                  ("Edges", ["Edge40"], "Edge40"),
                  (delete_object("Box"), "no Base"))

    def make(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length = box.Width = box.Height = 20
        self.doc.recompute()
        edge = next("Edge%d" % (i + 1) for i, e in enumerate(box.Shape.Edges)
                    if abs(e.CenterOfMass.y) < 1e-9 and abs(e.CenterOfMass.z - 20) < 1e-9)
        return dn.makeRound(box, [edge], 3.0)


class TestSculptContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Patch", "Placement", FreeCAD.Placement(V(0, 0, 5), FreeCAD.Rotation()))
    edit = ("TensionU", 3.0)
    bad_inputs = (("Mass", -1.0, "Mass must be > 0"),
                  ("TensionU", NAN, "TensionU"),
                  ("SpringSpread", NAN, "SpringSpread"),
                  ("Tolerance", NAN, "Tolerance"),
                  ("SpringU", [NAN], "spring 1"),
                  ("SpringStiffness", [NAN], "stiffness"),
                  (missing_sub_element("Source", "Face9"), "has no Face9"),
                  (delete_object("Patch"), "no Source"))

    def make(self):
        patch = self.doc.addObject("Part::Feature", "Patch")
        patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.doc.recompute()
        obj = dn.makeSculpt(patch)
        obj.SpringU, obj.SpringV = [1.5], [1.5]
        obj.SpringTarget, obj.SpringStiffness = [V(50, 40, 20)], [50.0]
        self.doc.recompute()
        return obj


class TestFitContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Cloud", "Points", Points.Points([V(x, y, 0.1 * x * y) for x in range(5) for y in range(5)]))
    edit = ("PolesU", 6)
    bad_inputs = (("Tension", NAN, "Tension"),
                  ("SpringConstant", NAN, "SpringConstant"),
                  ("Margin", NAN, "Margin"),
                  ("Tolerance", NAN, "Tolerance"),
                  ("DegreeU", 7, "degree"),
                  (delete_object("Cloud"), "no Source"))

    def make(self):
        cloud = self.doc.addObject("Points::Feature", "Cloud")
        kernel = Points.Points()
        kernel.addPoints([V(*map(float, p)) for p in fit_samples.convex_concave_19()])
        cloud.Points = kernel
        self.doc.recompute()
        return dn.makeFit(cloud)


class TestMorphContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("EllipseB", "MajorRadius", 4.0)
    edit = ("Height", 5.0)
    bad_inputs = (("Offset", 1.5, "Offset"),
                  ("Offset", NAN, "Offset"),
                  ("TensionV", NAN, "TensionV"),
                  ("RigidityUU", NAN, "RigidityUU"),
                  (delete_object("EllipseB"), "ShapeB"))

    def make(self):
        a = self.doc.addObject("Part::Ellipse", "EllipseA")
        b = self.doc.addObject("Part::Ellipse", "EllipseB")
        for e in (a, b):
            e.MajorRadius, e.MinorRadius = 3.0, 1.0
        b.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(0, 0, 1), 90))
        self.doc.recompute()
        return dn.makeMorph(a, b)


class TestTrimmedPatchContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Patch", "Placement", FreeCAD.Placement(V(0, 0, 5), FreeCAD.Rotation()))
    edit = ("SpringStiffness", [10.0])
    bad_inputs = (("Ghost", 2.0, "Ghost"),
                  ("Ghost", NAN, "Ghost"),
                  ("LoopTolerance", NAN, "LoopTolerance"),
                  ("Mass", NAN, "Mass"),
                  ("SpringU", [9.0], "spring 1"),
                  (delete_object("Patch"), "no Source"))

    def make(self):
        patch = self.doc.addObject("Part::Feature", "Patch")
        patch.Shape = Part.Face(flat_patch(7, 100.0, 4.0))
        self.doc.recompute()
        circle = Part.Geom2d.Circle2d
        loops = [circle(FreeCAD.Base.Vector2d(2, 2), 1.7), circle(FreeCAD.Base.Vector2d(2, 2), 0.6)]
        obj = dn.makeTrimmedPatch(patch, loops)
        obj.SpringU, obj.SpringV = [2.0], [3.0]
        obj.SpringTarget, obj.SpringStiffness = [V(50, 75, 20)], [50.0]
        self.doc.recompute()
        return obj


class TestFFDContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Box", "Length", 12.0)
    edit = ("SpringTarget", [V(5, 4, 9)])
    bad_inputs = (("LatticeX", 1, "LatticeX"),
                  ("Tolerance", NAN, "Tolerance"),
                  ("TensionU", NAN, "TensionU"),
                  ("Mass", NAN, "Mass"),
                  ("SpringStiffness", [NAN], "stiffness"),
                  ("SpringTarget", [V(NAN, 0, 0)], "target"),
                  (delete_object("Box"), "no Base"))

    def make(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length, box.Width, box.Height = 10, 8, 6
        self.doc.recompute()
        return dn.makeFFD(box, springs=[((5, 4, 6), (5, 4, 8), 100.0)], fix=["zmin"])

    def test_a_file_with_a_bare_float_tolerance_reopens_with_a_length(self):
        obj = self.made()
        obj.removeProperty("Tolerance")
        obj.addProperty("App::PropertyFloat", "Tolerance", "Solver", "as saved before 0.1")
        obj.Tolerance = 0.02
        obj = self.reopened(obj)
        self.assertEqual(obj.getTypeIdOfProperty("Tolerance"), "App::PropertyLength")
        self.assertEqual(obj.Tolerance.Value, 0.02)
        obj.touch()
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIn("tolerance 0.02 mm", obj.Status)


class TestSweepContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Path", "Z2", 12.0)
    edit = ("ProfileSpringStiffness", [20.0])
    bad_inputs = (("ProfileTension", NAN, "ProfileTension"),
                  ("Tolerance", NAN, "Tolerance"),
                  ("SpringU", [NAN], "SpringU"),
                  ("ProfileFixed", [99], "99"),
                  (delete_object("Path"), "no trajectory"))

    def make(self):
        profile = self.doc.addObject("Part::Feature", "Profile")
        profile.Shape = Part.makeCircle(2.0)
        path = self.doc.addObject("Part::Line", "Path")
        path.X2, path.Y2, path.Z2 = 0.0, 0.0, 10.0
        self.doc.recompute()
        return dn.makeSweep(profile, path, ProfileSpringU=[0.25], ProfileSpringTarget=[V(0, 3, 0)],
                            ProfileSpringStiffness=[5.0])


class TestSwingContract(FeatureContractMixin, unittest.TestCase):
    input_edit = ("Trajectory", "Shape", Part.makeCircle(1.5))
    edit = ("Alpha", 1.5)
    bad_inputs = (("Alpha", NAN, "Alpha"),
                  ("ProfileRigidity", -1.0, "ProfileRigidity"),
                  ("TrajectoryTension", NAN, "TrajectoryTension"),
                  (delete_object("Trajectory"), "no trajectory"))

    def make(self):
        profile = self.doc.addObject("Part::Feature", "Profile")
        profile.Shape = Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0))
        trajectory = self.doc.addObject("Part::Feature", "Trajectory")
        trajectory.Shape = Part.makeCircle(1.0)
        self.doc.recompute()
        return dn.makeSwing(profile, trajectory)


if __name__ == "__main__":
    unittest.main()
