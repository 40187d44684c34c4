# SPDX-License-Identifier: GPL-3.0-or-later
"""The DNurbsRound feature in a document: recompute, follow the base, fail cleanly,
keep the last good shape, save and reopen."""

import os
import tempfile
import unittest

import FreeCAD

from DNurbsWorkbench import solver
from DNurbsWorkbench.features.round import makeRound


def _front_top_edge(shape):
    for i, e in enumerate(shape.Edges):
        c = e.CenterOfMass
        if abs(c.y) < 1e-9 and abs(c.z - shape.BoundBox.ZMax) < 1e-9:
            return "Edge%d" % (i + 1)
    raise LookupError("no front top edge")


class TestRoundFeature(unittest.TestCase):
    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")
        self.doc = FreeCAD.newDocument("RoundTest")
        self.box = self.doc.addObject("Part::Box", "Box")
        self.box.Length, self.box.Width, self.box.Height = 20, 20, 20
        self.doc.recompute()
        self.edge = _front_top_edge(self.box.Shape)

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def test_rounds_and_follows_the_base(self):
        rnd = makeRound(self.box, [self.edge], 3.0)
        self.assertTrue(rnd.Shape.isValid())
        removed = 8000.0 - rnd.Shape.Volume
        self.assertGreater(removed, 30.0)
        self.assertIn("G2", rnd.Status)
        self.box.Length = 30
        self.doc.recompute()
        self.assertTrue(rnd.Shape.isValid())
        self.assertAlmostEqual(rnd.Shape.optimalBoundingBox().XLength, 30.0, places=6)
        # the blend runs along the whole (longer) edge: 1.5 times the removed volume
        self.assertAlmostEqual(12000.0 - rnd.Shape.Volume, 1.5 * removed, delta=1e-6 * removed)

    def test_failure_keeps_last_good_shape(self):
        rnd = makeRound(self.box, [self.edge], 3.0)
        good = rnd.Shape.Volume
        rnd.Radius = 25.0
        self.doc.recompute()
        self.assertIn("Invalid", rnd.State)
        self.assertTrue(rnd.Status.startswith("failed: %s: %s: radius 25 mm exceeds" % (rnd.Label, self.edge)),
                        rnd.Status)
        self.assertAlmostEqual(rnd.Shape.Volume, good, places=9)
        rnd.Radius = 2.0
        self.doc.recompute()
        self.assertNotIn("Invalid", rnd.State)
        self.assertGreater(rnd.Shape.Volume, good)

    def test_missing_edge_names_the_edge(self):
        rnd = makeRound(self.box, [self.edge], 3.0)
        rnd.Edges = ["Edge40"]
        self.doc.recompute()
        self.assertIn("Invalid", rnd.State)
        self.assertIn("Edge40", rnd.Status)

    def test_g1_and_shape_controls(self):
        rnd = makeRound(self.box, [self.edge], 3.0, "G1")
        g1 = rnd.Shape.Volume
        rnd.Continuity = "G2"
        rnd.Fullness = 1.3
        self.doc.recompute()
        self.assertTrue(rnd.Shape.isValid())
        self.assertNotAlmostEqual(rnd.Shape.Volume, g1, places=3)

    def test_save_and_reopen(self):
        rnd = makeRound(self.box, [self.edge], 3.0)
        volume, name = rnd.Shape.Volume, rnd.Name
        path = os.path.join(tempfile.mkdtemp(prefix="dnurbs-round-"), "round.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        rnd = self.doc.getObject(name)
        self.assertEqual(type(rnd.Proxy).__name__, "DNurbsRound")
        self.assertAlmostEqual(rnd.Shape.Volume, volume, places=6)
        rnd.touch()
        self.doc.recompute()
        self.assertAlmostEqual(rnd.Shape.Volume, volume, places=6)

    def test_corner_follows_the_base(self):
        # the three edges at a box corner: one corner patch, which moves with the box
        corner = FreeCAD.Vector(20, 20, 20)
        names = ["Edge%d" % (i + 1) for i, e in enumerate(self.box.Shape.Edges)
                 if any((v.Point - corner).Length < 1e-9 for v in e.Vertexes)]
        rnd = makeRound(self.box, names, 3.0)
        self.assertTrue(rnd.Shape.isValid())
        self.assertEqual(len(rnd.Shape.Faces), 10)
        self.assertIn("1 corner patch", rnd.Status)
        removed = 8000.0 - rnd.Shape.Volume
        self.box.Length = 30
        self.doc.recompute()
        self.assertNotIn("Invalid", rnd.State)
        self.assertTrue(rnd.Shape.isValid())
        self.assertEqual(len(rnd.Shape.Faces), 10)
        self.assertAlmostEqual(rnd.Shape.optimalBoundingBox().XLength, 30.0, places=6)
        # the edge along x is 10 mm longer: its blend's (constant) section removes
        # 10 mm more of the same cross-section area; corner and other blends are moved
        edge_x = [n for n in names if abs(self.box.Shape.getElement(n).BoundBox.XLength - 30)
                  < 1e-9]
        self.assertEqual(len(edge_x), 1)
        single = makeRound(self.box, edge_x, 3.0, name="Single")
        area = (12000.0 - single.Shape.Volume) / 30.0
        self.assertAlmostEqual(12000.0 - rnd.Shape.Volume, removed + 10.0 * area,
                               delta=1e-6 * removed)

    def test_top_edges_mitred(self):
        names = ["Edge%d" % (i + 1) for i, e in enumerate(self.box.Shape.Edges)
                 if abs(e.BoundBox.ZMin - 20) < 1e-9 and abs(e.BoundBox.ZMax - 20) < 1e-9]
        rnd = makeRound(self.box, names, 3.0, "G1")
        self.assertTrue(rnd.Shape.isValid())
        self.assertEqual(len(rnd.Shape.Faces), 10)

    def test_bad_arguments(self):
        with self.assertRaises(ValueError):
            makeRound(None, ["Edge1"], 1.0)
        with self.assertRaises(ValueError):
            makeRound(self.box, [], 1.0)
        with self.assertRaises(ValueError):
            makeRound(self.box, ["Edge1"], -2.0)
        with self.assertRaises(ValueError):
            makeRound(self.box, ["Edge1"], 1.0, "G7")


if __name__ == "__main__":
    unittest.main()
