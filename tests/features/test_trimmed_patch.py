# SPDX-License-Identifier: GPL-3.0-or-later
"""features/trimmed_patch.py: the trimmed D-NURBS patch feature in a real document:
loops from the face, from curves and from sketches; recompute on change; clear
failures that keep the last good shape; save, reopen, recompute."""

import math
import unittest

import FreeCAD
import Part

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples
from DNurbsWorkbench.features.trimmed_patch import loop_data
from DNurbsWorkbench.geometry.trim_fig1 import flat_patch

from tests.support.documents import DocumentTestMixin

V2 = FreeCAD.Base.Vector2d
JACOBIAN = 25.0 ** 2  # the flat patch maps (u, v) in [0, 4]^2 onto 100 mm x 100 mm


def face_data(shape):
    """Exact tuples of the face's surface, and its edges' pcurve end points (the vertices'
    3D points come from OpenCASCADE's edge curves, saved in text with 17 digits)."""
    face = shape.Faces[0]
    s = face.Surface
    ends = []
    for edge in face.Edges:
        curve, first, last = face.curveOnSurface(edge)
        ends += [(curve.value(t).x, curve.value(t).y) for t in (first, last)]
    return (tuple(tuple((p.x, p.y, p.z) for p in row) for row in s.getPoles()),
            tuple(s.getUKnots()), tuple(s.getVKnots()), len(face.Edges), tuple(ends))


class TrimmedPatchTestCase(DocumentTestMixin, unittest.TestCase):
    def setUp(self):
        super().setUp()
        if not dn.solver.available():
            self.skipTest("solver not built")
        self.patch = self.doc.addObject("Part::Feature", "Patch")
        self.patch.Shape = Part.Face(flat_patch(7, 100.0, 4.0))
        self.doc.recompute()

    def annulus(self, r_out=1.7, r_in=0.6):
        return [Part.Geom2d.Circle2d(V2(2.0, 2.0), r_out), Part.Geom2d.Circle2d(V2(2.0, 2.0), r_in)]

    def hold_all(self, obj):
        obj.FixedControlPoints = list(range(49))  # nothing moves: the trim alone shows
        self.doc.recompute()


class TestLoops(TrimmedPatchTestCase):
    def test_curves_are_stored_exactly_and_trim_the_face(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        self.hold_all(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        face = obj.Shape.Faces[0]
        self.assertTrue(face.isValid())
        self.assertEqual(len(face.Wires), 2)
        area = math.pi * (1.7 ** 2 - 0.6 ** 2) * JACOBIAN
        self.assertLess(abs(face.Area - area) / area, 1e-6)
        self.assertIn("2 loop(s)", obj.Status)
        self.assertEqual(list(obj.Loops), [])
        self.assertTrue(obj.LoopData)

    def test_the_faces_own_loops(self):
        plate = Part.makePlane(80.0, 60.0)
        hole = Part.Face(Part.Wire(Part.makeCircle(15.0, FreeCAD.Vector(30.0, 25.0, 0))))
        holed = self.doc.addObject("Part::Feature", "Holed")
        holed.Shape = plate.cut(hole)
        self.doc.recompute()
        obj = dn.makeTrimmedPatch(holed)
        obj.FixedControlPoints = [0, 1, 2, 3]  # a plane converts to 2 x 2 poles
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        area = 80.0 * 60.0 - math.pi * 15.0 ** 2
        self.assertLess(abs(obj.Shape.Area - area) / area, 1e-6)

    def test_sketch_loops_follow_the_sketch(self):
        sketch = self.doc.addObject("Sketcher::SketchObject", "Loops")
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(2.0, 2.0, 0), FreeCAD.Vector(0, 0, 1), 1.5))
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(2.2, 2.0, 0), FreeCAD.Vector(0, 0, 1), 0.5))
        self.doc.recompute()
        obj = dn.makeTrimmedPatch(self.patch, [sketch])
        self.hold_all(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        area = math.pi * (1.5 ** 2 - 0.5 ** 2) * JACOBIAN
        self.assertLess(abs(obj.Shape.Area - area) / area, 1e-6)
        sketch.delGeometry(1)
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(2.2, 2.0, 0), FreeCAD.Vector(0, 0, 1), 0.3))
        self.doc.recompute()
        area = math.pi * (1.5 ** 2 - 0.3 ** 2) * JACOBIAN
        self.assertLess(abs(obj.Shape.Area - area) / area, 1e-6)

    def test_springs_pull_toward_their_targets(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        target = FreeCAD.Vector(50.0, 75.0, 20.0)
        obj.SpringU, obj.SpringV, obj.SpringTarget, obj.SpringStiffness = [2.0], [3.0], [target], [50.0]
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        gap = (obj.Shape.Faces[0].Surface.value(2.0, 3.0) - target).Length
        self.assertLess(gap, 0.2 * 20.0)
        self.assertTrue(obj.Shape.isValid())

    def test_editing_the_source_recomputes(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        self.hold_all(obj)
        moved = self.patch.Shape.copy()
        moved.translate(FreeCAD.Vector(0, 0, 10))
        self.patch.Shape = moved
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertAlmostEqual(obj.Shape.BoundBox.ZMin, 10.0, places=9)


class TestFailures(TrimmedPatchTestCase):
    def test_crossing_sketch_loops_fail_and_keep_the_last_shape(self):
        sketch = self.doc.addObject("Sketcher::SketchObject", "Loops")
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(2.0, 2.0, 0), FreeCAD.Vector(0, 0, 1), 1.5))
        self.doc.recompute()
        obj = dn.makeTrimmedPatch(self.patch, [sketch])
        self.assertTrue(obj.isValid(), obj.getStatusString())
        good = face_data(obj.Shape)
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(3.2, 2.0, 0), FreeCAD.Vector(0, 0, 1), 0.5))
        self.assert_fails_with(obj, "TrimmedPatch: the outer loop and hole 1 cross or touch")
        self.assertEqual(face_data(obj.Shape), good)

    def test_loops_leaving_the_domain_or_open(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        obj.LoopData = loop_data([Part.Geom2d.Circle2d(V2(2, 2), 2.5)])
        self.assert_fails_with(obj, "the outer loop leaves the parameter domain")
        arc = Part.Geom2d.ArcOfCircle2d(Part.Geom2d.Circle2d(V2(2, 2), 1.0), 0.0, 3.0)
        obj.LoopData = loop_data([arc])
        self.assert_fails_with(obj, "the outer loop is not closed")

    def test_spring_outside_the_trim(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        obj.SpringU, obj.SpringV = [2.0], [2.0]  # in the hole
        obj.SpringTarget, obj.SpringStiffness = [FreeCAD.Vector(50, 50, 10)], [10.0]
        self.assert_fails_with(obj, "spring 1 at (u=2, v=2) lies outside the trimmed patch")

    def test_a_free_patch_without_springs(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        obj.HoldLoops = "Free"
        self.assert_fails_with(obj, "nothing holds the patch")

    def test_bad_properties(self):
        obj = dn.makeTrimmedPatch(self.patch, self.annulus())
        obj.FixedControlPoints = [3, 99]
        self.assert_fails_with(obj, "FixedControlPoints [99] out of range")
        obj.FixedControlPoints = []
        obj.Mass = -1.0
        self.assert_fails_with(obj, "Mass must be > 0")

    def test_make_refuses_before_creating_anything(self):
        before = len(self.doc.Objects)
        with self.assertRaises(ValueError):
            dn.makeTrimmedPatch(self.patch, [self.patch, Part.Geom2d.Circle2d(V2(2, 2), 1.0)])
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        with self.assertRaises(ValueError) as caught:
            dn.makeTrimmedPatch(box)
        self.assertIn("has 6 faces", str(caught.exception))
        self.assertEqual(len(self.doc.Objects), before + 1)


class TestPersistence(TrimmedPatchTestCase):
    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        # The sample's poles are short decimals: its BREP text reopens exactly.
        self.patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.doc.recompute()
        loops = [Part.Geom2d.Circle2d(V2(1.5, 1.5), 1.2), Part.Geom2d.Circle2d(V2(1.4, 1.6), 0.5)]
        obj = dn.makeTrimmedPatch(self.patch, loops)
        obj.SpringU, obj.SpringV = [1.5], [2.4]
        obj.SpringTarget, obj.SpringStiffness = [FreeCAD.Vector(50, 60, 20)], [50.0]
        obj.QuadratureDepth = 2
        self.doc.recompute()
        expected = face_data(obj.Shape)
        self.save_and_reopen("trimmed.FCStd")
        reopened = self.doc.getObject("TrimmedPatch")
        saved = face_data(reopened.Shape)
        self.assertEqual(saved[:4], expected[:4])  # the surface, exactly
        for a, b in zip(saved[4], expected[4]):     # pcurves: as FreeCAD's text BREP keeps them
            self.assertLess(max(abs(a[0] - b[0]), abs(a[1] - b[1])), 1e-14)
        reopened.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(face_data(reopened.Shape), expected)
        self.assertEqual(reopened.QuadratureDepth, 2)


if __name__ == "__main__":
    unittest.main()
