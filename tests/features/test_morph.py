# SPDX-License-Identifier: GPL-3.0-or-later
"""features/morph.py: the morph feature in a real document (sketches and Part features in,
surface or section out), T output, recompute on upstream edits, save and reopen, errors."""

import math
import unittest

import FreeCAD
import Part
import Sketcher

import DNurbsWorkbench as dn

from tests.geometry.test_morph import A_AXIS, B_AXIS, ELLIPSE_AREA, green_area, polygon
from tests.support.documents import DocumentTestMixin

V = FreeCAD.Vector


def surface_data(shape):
    """Exact tuples of a face's poles, weights, knots, multiplicities, degrees, periodicity."""
    s = shape.Faces[0].Surface
    return (tuple(tuple((p.x, p.y, p.z) for p in row) for row in s.getPoles()),
            tuple(tuple(row) for row in s.getWeights()), tuple(s.getUKnots()),
            tuple(s.getVKnots()), tuple(s.getUMultiplicities()), tuple(s.getVMultiplicities()),
            s.UDegree, s.VDegree, s.isUPeriodic(), s.isVPeriodic())


def assert_close(test, saved, expected, tolerance=1e-14):
    """Nested tuples equal up to ``tolerance`` (BREP text keeps fewer digits than a float)."""
    if isinstance(expected, tuple):
        test.assertEqual(len(saved), len(expected))
        for s, e in zip(saved, expected):
            assert_close(test, s, e, tolerance)
    elif isinstance(expected, float):
        test.assertLessEqual(abs(saved - expected), tolerance * max(1.0, abs(expected)))
    else:
        test.assertEqual(saved, expected)


def curve_data(shape):
    c = shape.Edges[0].Curve
    return (tuple(tuple(p) for p in c.getPoles()), tuple(c.getWeights()), tuple(c.getKnots()),
            tuple(c.getMultiplicities()), c.Degree, c.isPeriodic())


def square_sketch(doc, name="Sketch", size=4.0, z=0.0):
    """A closed square sketch with coincident corners (what a user draws)."""
    sketch = doc.addObject("Sketcher::SketchObject", name)
    sketch.Placement = FreeCAD.Placement(V(0, 0, z), FreeCAD.Rotation())
    c = [V(-size / 2, -size / 2, 0), V(size / 2, -size / 2, 0), V(size / 2, size / 2, 0),
         V(-size / 2, size / 2, 0)]
    for k in range(4):
        sketch.addGeometry(Part.LineSegment(c[k], c[(k + 1) % 4]), False)
    for k in range(4):
        sketch.addConstraint(Sketcher.Constraint("Coincident", k, 2, (k + 1) % 4, 1))
    return sketch


class MorphTestCase(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        # Parametric inputs: after reopening they recompute to exactly the same edges.
        self.a = self.doc.addObject("Part::Ellipse", "EllipseA")
        self.b = self.doc.addObject("Part::Ellipse", "EllipseB")
        for e in (self.a, self.b):
            e.MajorRadius, e.MinorRadius = A_AXIS, B_AXIS
        self.b.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(0, 0, 1), 90))
        self.doc.recompute()


class TestMorphFeature(MorphTestCase):

    def test_recomputes_to_the_blending_surface(self):
        obj = dn.makeMorph(self.a, self.b)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(len(obj.Shape.Faces), 1)
        surface = obj.Shape.Faces[0].Surface
        self.assertEqual((surface.NbUPoles, surface.NbVPoles), (3, 6))
        self.assertAlmostEqual(float(obj.EstimatedRotation), 90.0, places=9)
        self.assertIn("free blend of 2 shapes, 3 x 6 control net", obj.Status)
        self.assertFalse(obj.Shape.isNull())

    def test_setting_t_outputs_the_section(self):
        obj = dn.makeMorph(self.a, self.b)
        obj.T = 0.5
        self.assertEqual(obj.Output, "Section")
        self.doc.recompute()
        self.assertEqual((len(obj.Shape.Faces), len(obj.Shape.Edges)), (0, 1))
        self.assertTrue(obj.Shape.Edges[0].isClosed())
        self.assertAlmostEqual(abs(green_area(obj.Shape.Edges[0])) / ELLIPSE_AREA, 0.5, places=9)
        self.assertIn("section at T = 0.5", obj.Status)
        obj.T = 1.0
        self.doc.recompute()
        gap = max(self.b.Shape.distToShape(Part.Vertex(p))[0]
                  for p in obj.Shape.Edges[0].discretize(50))
        self.assertLess(gap, 1e-9)
        obj.Output = "Surface"
        self.doc.recompute()
        self.assertEqual(len(obj.Shape.Faces), 1)

    def test_helical_preset_keeps_the_area(self):
        obj = dn.makeMorph(self.a, self.b, PreserveRotation=True, TensionU=0.0,
                           RigidityUU=1000.0, T=0.5)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertAlmostEqual(abs(green_area(obj.Shape.Edges[0])) / ELLIPSE_AREA, 1.0, places=9)
        self.assertIn("helical blend", obj.Status)

    def test_rotation_override(self):
        obj = dn.makeMorph(self.a, self.b, PreserveRotation=True, EstimateRotation=False,
                           Rotation=0.0, T=0.5)
        self.assertAlmostEqual(abs(green_area(obj.Shape.Edges[0])) / ELLIPSE_AREA, 0.5, places=9)
        self.assertAlmostEqual(float(obj.EstimatedRotation), 90.0, places=9)

    def test_editing_an_input_recomputes(self):
        obj = dn.makeMorph(self.a, self.b)
        self.b.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(0, 0, 1), 30))
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertAlmostEqual(float(obj.EstimatedRotation), 30.0, places=9)

    def test_sketches_in_parallel_planes_and_an_intermediate_shape(self):
        low = square_sketch(self.doc, "Low", 4.0, 0.0)
        high = square_sketch(self.doc, "High", 2.0, 10.0)
        middle = self.doc.addObject("Part::Feature", "Middle")
        middle.Shape = polygon([(-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (-1.5, 1.5)], 5.0)
        self.doc.recompute()
        obj = dn.makeMorph(low, high, intermediate=[middle], T=0.5)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        edge = obj.Shape.Edges[0]
        self.assertAlmostEqual(edge.BoundBox.ZMin, 5.0, places=9)
        self.assertLess(max(middle.Shape.distToShape(Part.Vertex(p))[0]
                            for p in edge.discretize(40)), 1e-9)

    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        obj = dn.makeMorph(self.a, self.b, PreserveRotation=True, Offset=0.05)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        expected = surface_data(obj.Shape)
        self.save_and_reopen("morph.FCStd")
        reopened = self.doc.getObject("Morph")
        assert_close(self, surface_data(reopened.Shape), expected)  # as saved
        self.assertEqual(reopened.Output, "Surface")              # restoring T changed nothing
        for o in self.doc.Objects:  # the ellipses too: the file holds their shapes as text
            o.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(surface_data(reopened.Shape), expected)  # as recomputed
        reopened.T = 0.3
        self.doc.recompute()
        section = curve_data(reopened.Shape)
        self.save_and_reopen("morph-section.FCStd")
        again = self.doc.getObject("Morph")
        self.assertEqual((again.Output, again.T), ("Section", 0.3))
        for o in self.doc.Objects:
            o.touch()
        self.doc.recompute()
        self.assertEqual(curve_data(again.Shape), section)


class TestMorphBadInput(MorphTestCase):

    def test_open_profile(self):
        line = self.doc.addObject("Part::Feature", "Open")
        line.Shape = Part.makePolygon([V(0, 0, 0), V(2, 0, 0), V(2, 2, 0)])
        self.doc.recompute()
        obj = dn.makeMorph(self.a, line)
        self.assert_fails_with(obj, "Morph: Open (ShapeB) is not closed")

    def test_planes_not_parallel(self):
        tilted = self.doc.addObject("Part::Feature", "Tilted")
        tilted.Shape = Part.makeCircle(1.0, V(0, 0, 3), V(0, 1, 1))
        self.doc.recompute()
        obj = dn.makeMorph(self.a, tilted)
        self.assert_fails_with(obj, "not parallel", "EllipseA (ShapeA)", "45 degrees")

    def test_missing_sub_element(self):
        obj = dn.makeMorph(self.a, self.b)
        good = surface_data(obj.Shape)
        obj.ShapeB = (self.b, ["Edge9"])
        self.assert_fails_with(obj, "EllipseB has no Edge9")
        self.assertEqual(surface_data(obj.Shape), good)  # the last good shape stays

    def test_bad_offset_and_recovery(self):
        obj = dn.makeMorph(self.a, self.b)
        obj.Offset = 1.5
        self.assert_fails_with(obj, "Offset must be in [0, 1)", "1.5")
        obj.Offset = 0.5
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())

    def test_no_stiffness_across(self):
        obj = dn.makeMorph(self.a, self.b)
        obj.TensionU = 0.0
        self.assert_fails_with(obj, "tension alpha11 or rigidity beta11 must be > 0")

    def test_make_refuses_bad_arguments_before_creating_anything(self):
        with self.assertRaises(ValueError):
            dn.makeMorph(self.a, "not an object")
        with self.assertRaises(ValueError) as caught:
            dn.makeMorph(self.a, self.b, Tension=3.0)
        self.assertIn("'Tension' is not a property", str(caught.exception))
        self.assertEqual([o.Name for o in self.doc.Objects], ["EllipseA", "EllipseB"])

    def test_api_function_is_exported(self):
        m = dn.morph(self.a.Shape, self.b.Shape)
        self.assertTrue(hasattr(m.surface, "NbUPoles"))
        self.assertTrue(m.section(0.25).isClosed())
        self.assertTrue(math.isclose(m.angles[0], 90.0))


if __name__ == "__main__":
    unittest.main()
