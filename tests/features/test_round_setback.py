# SPDX-License-Identifier: GPL-3.0-or-later
"""The DNurbsRound feature's Setback (issue 6): a box corner with the blends set back,
saved and reopened, recomputed with the box, and a setback too large refused."""

import unittest

import FreeCAD

from DNurbsWorkbench import solver
from DNurbsWorkbench.features.round import makeRound
from tests.support.documents import DocumentTestMixin


class TestRoundSetback(DocumentTestMixin, unittest.TestCase):
    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")
        super().setUp()
        self.box = self.doc.addObject("Part::Box", "Box")
        for side in ("Length", "Width", "Height"):
            setattr(self.box, side, 20)
        self.doc.recompute()
        corner = FreeCAD.Vector(20, 20, 20)
        self.names = ["Edge%d" % (i + 1) for i, e in enumerate(self.box.Shape.Edges)
                      if any((v.Point - corner).Length < 1e-9 for v in e.Vertexes)]

    def test_property(self):
        rnd = makeRound(self.box, self.names, 3.0)
        self.assertEqual(rnd.getTypeIdOfProperty("Setback"), "App::PropertyLength")
        self.assertEqual(rnd.getGroupOfProperty("Setback"), "Shape")
        self.assertIn("further back", rnd.getDocumentationOfProperty("Setback"))
        self.assertEqual(float(rnd.Setback), 0.0)
        self.assertEqual(len(rnd.Shape.Faces), 10)

    def test_setback_recomputes_saves_and_reopens(self):
        rnd = makeRound(self.box, self.names, 3.0)
        without = rnd.Shape.Volume
        rnd.Setback = 2.0
        self.doc.recompute()
        self.assertNotIn("Invalid", rnd.State)
        self.assertTrue(rnd.Shape.isValid())
        self.assertEqual(len(rnd.Shape.Faces), 11)
        self.assertIn("2 corner patch", rnd.Status)
        self.assertLess(rnd.Shape.Volume, without)
        volume, name = rnd.Shape.Volume, rnd.Name
        self.save_and_reopen("setback.FCStd")
        rnd = self.doc.getObject(name)
        self.box = self.doc.getObject("Box")
        self.assertEqual(float(rnd.Setback), 2.0)
        self.assertAlmostEqual(rnd.Shape.Volume, volume, places=6)
        rnd.touch()
        self.doc.recompute()
        self.assertAlmostEqual(rnd.Shape.Volume, volume, places=6)
        # follows the box: the edge along x grows by 10 mm
        self.box.Length = 30
        self.doc.recompute()
        self.assertNotIn("Invalid", rnd.State)
        self.assertEqual(len(rnd.Shape.Faces), 11)
        self.assertAlmostEqual(rnd.Shape.optimalBoundingBox().XLength, 30.0, places=6)

    def test_too_large_keeps_the_last_shape(self):
        rnd = makeRound(self.box, self.names, 3.0)
        rnd.Setback = 1.0
        self.doc.recompute()
        good = rnd.Shape.Volume
        rnd.Setback = 15.0
        self.assert_fails_with(rnd, "setback 15 mm is longer than the blend of")
        self.assertAlmostEqual(rnd.Shape.Volume, good, places=9)


if __name__ == "__main__":
    unittest.main()
