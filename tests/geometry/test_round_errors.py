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

    def test_end_face_too_oblique_to_trim_the_blend(self):
        # a quarter cylinder under a top tilted 35 degrees: at one end of the top rim
        # the side plane cuts the blend along some 10 mm of it; refused naming the
        # vertex, in both continuities (it was an IndexError from the assembly)
        solid = corpus.tilted_top(Part.makeCylinder(20, 30, V(0, 0, 0), V(0, 0, 1), 90), 35)
        rim = corpus.edges_where(solid, lambda e: e.Curve.TypeId == "Part::GeomEllipse",
                                 "tilted rim")
        for continuity in ("G1", "G2"):
            err = self.assertRefused("does not trim the blend cleanly", solid, rim, 2.0,
                                     continuity)
            self.assertTrue(err.element.startswith("Vertex"), err.element)
        # the bottom rim of the same solid rounds (its end faces are square to it)
        bottom = corpus.edges_where(solid, lambda e: e.Curve.TypeId == "Part::GeomCircle" and
                                    abs(e.BoundBox.ZMax) < 1e-9, "bottom rim")
        self.assertTrue(round_edges(solid, bottom, 2.0, "G2").isValid())

    def test_two_blends_and_a_sharp_edge_of_the_other_kind(self):
        # the L's concave inner edge and one convex front edge meet the other convex
        # front edge, not selected: neither a miter nor a corner can close it
        bracket = corpus.build_round_bracket()
        inner = corpus.edges_near(bracket, V(6, 20, 6))[0]
        front = corpus.edges_near(bracket, V(33, 0, 6))[0]
        wall = corpus.edges_near(bracket, V(6, 0, 23))[0]
        err = self.assertRefused("meet here", bracket, [inner, front], 2.5)
        corner = [i for i, v in enumerate(bracket.Vertexes)
                  if (v.Point - V(6, 0, 6)).Length < 1e-9][0]
        self.assertEqual(err.element, "Vertex%d" % (corner + 1))
        self.assertTrue(str(err).startswith("Vertex%d:" % (corner + 1)))
        for name in (inner, front, wall):
            self.assertIn(name, str(err))
        self.assertIn("select %s too" % wall, str(err))

    def test_skewed_corner_on_a_curved_face_rounds_in_g1(self):
        # a quarter cylinder under a tilted top: the end sections meet at 75.1 degrees
        # on the cylinder, where the G1 blends' curvatures across disagreed with the
        # face's and the corner blocks' twist rows could not agree (refused, 1.4e-5
        # mm); now rounded as in G2 (the corpus checks: test_vertex_blends)
        case = corpus.skewed_curved_cases()[0]
        report = {}
        solid = round_edges(case.shape, case.edges, case.radius, "G1", report=report)
        self.assertTrue(solid.isValid())
        self.assertLessEqual(report["seams"]["gap"], 1e-7)

    def test_skewed_corner_closed_form_refused_in_g2(self):
        # the flat ends are rows of the relaxation: the closed-form sections have none
        prism = corpus.parallelogram_prism()
        pyramid = corpus.pyramid(corpus.regular_polygon(4, 10.0), V(0, 0, 12))
        err = self.assertRefused("method 'dnurbs'", pyramid,
                                 corpus.at_vertex(pyramid, V(0, 0, 12)), 0.5, "G2",
                                 method="closed_form")
        self.assertTrue(err.element.startswith("Edge"))
        # a prism's skewed corner collapses where it is skewed: no flat ends needed
        self.assertTrue(round_edges(prism, corpus.at_vertex(prism, V(26, 18, 20)), 2.0, "G2",
                                    method="closed_form").isValid())

    def test_half_round_boss_on_a_plate_edge_refused(self):
        # a half-round boss flush with the plate's front: the second pass's ball runs
        # off the boss base's blend onto the plate (its faces change away from the
        # joint); refused, never a wrong solid
        plate = Part.makeBox(40, 40, 5, V(0, 0, -5))
        boss = Part.makeCylinder(6, 10, V(20, 0, 0)).common(Part.makeBox(20, 10, 10, V(10, 0, 0)))
        solid = plate.fuse(boss).removeSplitter()
        base = corpus.edges_where(solid, lambda e: hasattr(e.Curve, "Radius") and
                                  abs(e.CenterOfMass.z) < 1e-9, "base arc")
        front = corpus.edges_where(solid, lambda e: abs(e.BoundBox.YMax) < 1e-9 and
                                   abs(e.BoundBox.ZMin) < 1e-9 and abs(e.BoundBox.ZMax) < 1e-9,
                                   "plate front")
        vertical = corpus.edges_where(solid, lambda e: abs(e.BoundBox.YMax) < 1e-9 and
                                      abs(e.BoundBox.ZMin) < 1e-9 and
                                      abs(e.BoundBox.ZMax - 10) < 1e-9, "boss verticals")
        err = self.assertRefused("pass 2", solid, base + front + vertical, 1.5)
        self.assertIn(base[0], str(err))
        # named as a ball running off the earlier blend, not as a radius to reduce, and
        # by an edge the user selected
        self.assertIn("runs off the blends", str(err))
        self.assertIn(err.element, front + vertical)

    def test_apex_with_edges_left_sharp(self):
        pyramid = corpus.pyramid(corpus.regular_polygon(4, 10.0), V(0, 0, 12))
        names = corpus.at_vertex(pyramid, V(0, 0, 12))
        err = self.assertRefused("4 faces meet here and 3 of its 4 edges are rounded", pyramid,
                                 names[:3], 0.5, "G1")
        self.assertIn("select %s too" % names[3], str(err))
        self.assertTrue(err.element.startswith("Vertex"))
        # one edge alone runs into the apex, where no end face closes it
        err = self.assertRefused("4 faces and 4 edges meet at this end", pyramid, names[:1],
                                 0.5, "G1")
        self.assertIn("exactly three faces", str(err))
        self.assertTrue(err.element.startswith("Vertex"))

    def test_apex_of_mixed_kinds(self):
        # a pyramid over a dart: the edge up from the dart's reflex corner is concave
        dart = corpus.pyramid([(-10, -10), (0, -3), (10, -10), (0, 10)], V(0, 0, 12))
        names = corpus.at_vertex(dart, V(0, 0, 12))
        err = self.assertRefused("4 rounded edges meet here, convex", dart, names, 0.5, "G1")
        self.assertIn("rounded only with edges of one kind", str(err))
        self.assertTrue(err.element.startswith("Vertex"))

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
