# SPDX-License-Identifier: GPL-3.0-or-later
"""round_edges refuses what it cannot do, with messages naming the element and reason."""

import unittest

import FreeCAD
import Part

from DNurbsWorkbench.geometry import RadiusTooLarge, RoundError, round_edges
from DNurbsWorkbench.geometry.blend_patch import Tolerances
from tests.geometry import corpus

V = FreeCAD.Vector


class TestRadiusLimits(unittest.TestCase):
    def test_plane_face_too_narrow(self):
        # the top face is 6 mm deep: a 90-degree edge's contact line sits r from the edge
        box = Part.makeBox(20, 6, 20)
        name = corpus.edges_near(box, V(10, 0, 20))[0]
        with self.assertRaises(RadiusTooLarge) as ctx:
            round_edges(box, [name], 8.0)
        err = ctx.exception
        self.assertEqual(err.element, name)
        self.assertTrue(str(err).startswith(name + ": radius 8 mm exceeds"), str(err))
        self.assertAlmostEqual(err.limit, 6.0, delta=0.05)
        self.assertIn("about 6 mm", str(err))
        # just under the limit works
        self.assertTrue(round_edges(box, [name], 5.5).isValid())

    def test_hole_smaller_than_ball(self):
        block = Part.makeBox(40, 40, 20, V(-20, -20, -20)).cut(
            Part.makeCylinder(8, 10, V(0, 0, -10))).removeSplitter()
        name = corpus.circle_edges(block, -10, 8)[0]
        with self.assertRaises(RadiusTooLarge) as ctx:
            round_edges(block, [name], 10.0)
        self.assertAlmostEqual(ctx.exception.limit, 8.0, delta=0.05)

    def test_post_smaller_than_ball(self):
        post = Part.makeCylinder(3, 20)
        name = corpus.circle_edges(post, 20, 3)[0]
        with self.assertRaises(RadiusTooLarge) as ctx:
            round_edges(post, [name], 5.0)
        self.assertAlmostEqual(ctx.exception.limit, 3.0, delta=0.05)


class TestRefusals(unittest.TestCase):
    def setUp(self):
        self.box = Part.makeBox(20, 20, 20)

    def assertRefused(self, text, *args, **kwargs):
        with self.assertRaises(ValueError) as ctx:
            round_edges(*args, **kwargs)
        self.assertIn(text, str(ctx.exception))
        return ctx.exception

    def test_edges_meeting_at_a_vertex(self):
        front = corpus.edges_near(self.box, V(10, 0, 20))[0]
        left = corpus.edges_near(self.box, V(0, 10, 20))[0]
        err = self.assertRefused("meet here", self.box, [front, left], 2.0)
        corner = [i for i, v in enumerate(self.box.Vertexes)
                  if (v.Point - V(0, 0, 20)).Length < 1e-9][0]
        self.assertEqual(err.element, "Vertex%d" % (corner + 1))
        self.assertTrue(str(err).startswith("Vertex%d:" % (corner + 1)))
        self.assertIn(front, str(err))
        self.assertIn(left, str(err))

    def test_bad_arguments(self):
        self.assertRefused("the shape has no Edge99", self.box, ["Edge99"], 2.0)
        self.assertRefused("not an edge name", self.box, ["Face1"], 2.0)
        self.assertRefused("must be one solid", self.box.Faces[0], ["Edge1"], 2.0)
        self.assertRefused("radius must be positive", self.box, ["Edge1"], -1.0)
        self.assertRefused("radius must be a number", self.box, ["Edge1"], "big")
        self.assertRefused("continuity must be", self.box, ["Edge1"], 1.0, "G3")
        self.assertRefused("no edges", self.box, [], 1.0)
        self.assertRefused("fullness must be positive", self.box, ["Edge1"], 1.0, fullness=0)
        self.assertRefused("unknown option", self.box, ["Edge1"], 1.0, colour="red")
        other = Part.makeBox(5, 5, 5).Edges[0]
        other.translate(V(100, 0, 0))
        self.assertRefused("not part of the shape", self.box, [other], 1.0)

    def test_tangent_edge(self):
        slot = {c.name: c for c in corpus.cases()}["slot_rim"].shape
        name = corpus.edges_where(slot, lambda e: abs(e.BoundBox.ZMax - e.BoundBox.ZMin - 8) < 1e-9
                                  and e.BoundBox.XMin > 19.9, "a tangent seam")[0]
        self.assertRefused("tangentially", slot, [name], 1.0)

    def test_reentrant_end(self):
        # a pocket's rim edge ends where the top face turns round the pocket's corner
        block = corpus.rectangular_pocket()
        name = corpus.edges_near(block, V(20, 12, 20))[0]
        err = self.assertRefused("re-entrant corner", block, [name], 2.0)
        self.assertTrue(err.element.startswith("Vertex"))
        self.assertIn(name, str(err))

    def test_overlapping_blends(self):
        thin = Part.makeBox(20, 4, 20)
        names = corpus.edges_near(thin, V(10, 0, 20)) + corpus.edges_near(thin, V(10, 4, 20))
        self.assertRefused("overlap", thin, names, 3.0)
        self.assertTrue(round_edges(thin, names, 1.5).isValid())

    def test_never_returns_a_solid_missing_the_limits(self):
        # sampling far too coarsely along a rim: the seams miss 1e-7 mm, and the
        # independent check before returning must refuse the result
        post = Part.makeCylinder(10, 20)
        name = corpus.circle_edges(post, 20, 10)[0]
        sloppy = Tolerances(gap=1e-3, angle=1e-3, curvature=1e9)
        self.assertRefused("misses its continuity limits", post, [name], 2.0,
                           tolerances=sloppy, shortcuts=False)


if __name__ == "__main__":
    unittest.main()
