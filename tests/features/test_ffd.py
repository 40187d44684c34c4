# SPDX-License-Identifier: GPL-3.0-or-later
"""features/ffd.py: the free-form deformation feature in a real document:
recompute, follow the base, fail with one clear line, keep the last good shape,
save -> reopen -> recompute identical."""

import math
import unittest

import FreeCAD

import DNurbsWorkbench as dn
from DNurbsWorkbench import solver

from tests.support.documents import DocumentTestMixin, saved_python_states

V = FreeCAD.Vector


def shape_data(shape):
    """Exact tuples of the vertices and of every face's and edge's B-spline data."""
    def bspline(g):
        if hasattr(g, "NbUPoles"):
            return (tuple(tuple((p.x, p.y, p.z) for p in row) for row in g.getPoles()),
                    tuple(g.getUKnots()), tuple(g.getVKnots()), tuple(g.getUMultiplicities()),
                    tuple(g.getVMultiplicities()))
        if hasattr(g, "NbPoles"):
            return tuple((p.x, p.y, p.z) for p in g.getPoles()), tuple(g.getKnots())
        return type(g).__name__
    return (tuple((v.X, v.Y, v.Z) for v in shape.Vertexes),
            tuple(bspline(f.Surface) for f in shape.Faces),
            tuple(bspline(e.Curve) for e in shape.Edges if not e.Degenerated))


class FFDTestCase(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")
        super().setUp()
        self.box = self.doc.addObject("Part::Box", "Box")
        self.box.Length, self.box.Width, self.box.Height = 10, 8, 6
        self.doc.recompute()

    def make_pull(self, rise=2.0):
        return dn.makeFFD(self.box, springs=[((5, 4, 6), (5, 4, 6 + rise), 100.0)], fix=["zmin"])


class TestFFDFeature(FFDTestCase):

    def test_without_springs_the_shape_is_the_base(self):
        obj = dn.makeFFD(self.box)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(len(obj.Shape.Vertexes), 8)
        for a, b in zip(obj.Shape.Vertexes, self.box.Shape.Vertexes):
            self.assertLess((a.Point - b.Point).Length, 1e-9)
        self.assertIn("affine", obj.Status)
        self.assertEqual(obj.getEditorMode("Status"), ["ReadOnly"])

    def test_pull_raises_the_top_and_keeps_the_bottom(self):
        obj = self.make_pull()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        shape = obj.Shape
        self.assertTrue(shape.isValid())
        self.assertEqual(len(shape.Solids), 1)
        self.assertGreater(shape.BoundBox.ZMax, 7.5)
        for a, b in zip(shape.Vertexes, self.box.Shape.Vertexes):
            if b.Z == 0.0:
                self.assertLess((a.Point - b.Point).Length, 1e-9)
        self.assertIn("deviation", obj.Status)
        self.assertEqual(list(obj.HeldFaces), ["zmin"])

    def test_follows_the_base(self):
        obj = self.make_pull()
        first = shape_data(obj.Shape)
        self.box.Height = 9
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertNotEqual(shape_data(obj.Shape), first)
        self.assertGreater(obj.Shape.BoundBox.ZMax, 9.0)

    def test_editing_a_property_recomputes(self):
        obj = self.make_pull()
        first = shape_data(obj.Shape)
        obj.RigidityUU = 2.0
        self.assertIn("Touched", obj.State)
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertNotEqual(shape_data(obj.Shape), first)

    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        obj = self.make_pull(rise=1.7)
        obj.HeldPoints = [V(10, 8, 3)]
        obj.TensionW = 0.3
        obj.LatticeX, obj.DegreeX = 5, 3
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        expected = shape_data(obj.Shape)
        obj_vertices = [v.Point for v in obj.Shape.Vertexes]
        path = self.save_and_reopen("ffd.FCStd")
        self.assertEqual(saved_python_states(path)[("FFD", "Proxy")]["class"], "DNurbsFFD")
        reopened = self.doc.getObject("FFD")
        # as saved: FreeCAD 0.20 writes shapes as BREP text with 15 significant digits
        for a, b in zip(reopened.Shape.Vertexes, obj_vertices):
            self.assertLess((a.Point - b).Length, 1e-12)
        reopened.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(shape_data(reopened.Shape), expected)  # as recomputed
        self.assertEqual((reopened.LatticeX, reopened.DegreeX, reopened.TensionW), (5, 3, 0.3))


class TestFFDErrors(FFDTestCase):

    def test_bad_properties_fail_with_one_line_and_keep_the_last_shape(self):
        obj = self.make_pull()
        good = shape_data(obj.Shape)
        cases = [
            (("LatticeX", 0), ("FFD: LatticeX must be at least DegreeX + 1", "it is 0")),
            (("DegreeZ", 4), ("FFD: DegreeZ must be 1..3",)),
            (("LatticeY", 2), ("FFD: LatticeY must be at least DegreeY + 1 = 3",)),
            (("HeldFaces", ["top"]), ("FFD: fix: unknown face 'top'",)),
            (("SpringTarget", [V(5, 4, math.nan)]), ("FFD: spring 1 target", "NaN")),
            (("SpringPoint", [V(50, 4, 6)]), ("FFD: spring 1: point (50, 4, 6) lies outside",)),
            (("SpringStiffness", [1.0, 2.0]), ("FFD: the spring lists", "SpringStiffness has 2")),
            (("Mass", 0.0), ("FFD: Mass must be > 0",)),
            (("Tolerance", 1e-12), ("FFD: tolerance",)),
        ]
        for (prop, bad), fragments in cases:
            old = getattr(obj, prop)
            setattr(obj, prop, bad)
            self.assert_fails_with(obj, *fragments)
            self.assertEqual(shape_data(obj.Shape), good, prop)
            setattr(obj, prop, old)
            self.doc.recompute()
            self.assertTrue(obj.isValid(), "%s: %s" % (prop, obj.getStatusString()))

    def test_base_without_a_shape(self):
        obj = self.make_pull()
        obj.Base = None
        self.assert_fails_with(obj, "FFD: no Base object")

    def test_make_refuses_bad_arguments(self):
        with self.assertRaises(ValueError):
            dn.makeFFD(None)
        with self.assertRaises(ValueError):
            dn.makeFFD(self.box, springs=[(1, 2)])
        with self.assertRaises(ValueError):
            dn.makeFFD(self.box, stiffness=3.0)
        self.assertEqual([o.Name for o in self.doc.Objects], ["Box"])

    def test_folding_is_a_feature_failure(self):
        obj = self.make_pull()
        obj.SpringTarget = [V(5, 4, -30)]
        obj.SpringStiffness = [1e4]
        obj.RigidityUU = obj.RigidityVV = obj.RigidityWW = 0.0
        self.assert_fails_with(obj, "FFD: the deformation folds")


if __name__ == "__main__":
    unittest.main()
