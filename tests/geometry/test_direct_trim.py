# SPDX-License-Identifier: GPL-3.0-or-later
"""Planar faces trimmed at the contact curves directly (direct_trim.py) against the
splitter's route (BRepFeat_SplitShape on every face), on real roundings."""

import unittest
from unittest import mock

import FreeCAD
import Part

from DNurbsWorkbench.geometry import assembly, direct_trim, round_edges
from tests.geometry import corpus

V = FreeCAD.Vector

# planes, cylinders, cones, tori, spheres, revolved and free-form faces; convex and
# concave; closed rims, tangent chains, edges ending on curved faces, several edges
DIRECT = ("box_edge", "box_two_edges", "cylinder_rim", "boss_on_plate", "pocket_floor",
          "pocket_rim", "l_inner", "wedge_30", "wedge_150", "notch_60", "notch_120",
          "cone_base", "slot_rim", "corner_chain", "extrusion_top", "revolution_rim",
          "bracket", "square_pocket_floor", "square_pocket_corner", "torus_on_plate",
          "cylinder_end", "sphere_on_plate")


def _case(name):
    return {c.name: c for c in corpus.cases() + corpus.vertex_cases()}[name]


def _rounded(case, continuity, direct):
    """(result, whether the direct route built it)."""
    used = []
    original = assembly._assembled_directly

    def spy(*args):
        used.append(original(*args))
        return used[-1]

    patches = [mock.patch.object(assembly, "_assembled_directly", side_effect=spy)]
    if not direct:
        patches.append(mock.patch.object(direct_trim, "applicable", return_value=False))
    with patches[0]:
        if direct:
            result = round_edges(case.shape, case.edges, case.radius, continuity,
                                 **case.options)
        else:
            with patches[1]:
                result = round_edges(case.shape, case.edges, case.radius, continuity,
                                     **case.options)
    return result, any(r is not None for r in used)


class TestSameSolidAsTheSplitter(unittest.TestCase):
    def _compare(self, name, continuity):
        case = _case(name) if isinstance(name, str) else name
        fast, direct = _rounded(case, continuity, True)
        slow, _ = _rounded(case, continuity, False)
        self.assertTrue(direct, "the direct route was not taken")
        self.assertTrue(fast.isValid())
        self.assertEqual(len(fast.Solids), 1)
        self.assertTrue(fast.Shells[0].isClosed())
        self.assertEqual(len(fast.Faces), len(slow.Faces))
        self.assertEqual(len(fast.Edges), len(slow.Edges))
        self.assertAlmostEqual(fast.Volume, slow.Volume, delta=1e-9 * abs(slow.Volume))
        self.assertAlmostEqual(fast.Area, slow.Area, delta=1e-9 * slow.Area)

    def test_corpus_g2(self):
        for name in DIRECT:
            with self.subTest(case=name):
                self._compare(name, "G2")

    def test_corpus_g1(self):
        for name in ("box_edge", "cylinder_rim", "wedge_60", "l_inner", "slot_rim",
                     "bracket", "torus_on_plate"):
            with self.subTest(case=name):
                self._compare(name, "G1")

    def test_edges_cut_twice(self):
        # a face between two rounded edges (its side edges cut at both ends), a face
        # that is trimmed by one blend and an end face of another, holes' rims with
        # a straight edge on the same face
        box = Part.makeBox(20, 20, 20)
        plate = Part.makeBox(60, 30, 6).cut(Part.makeCylinder(5, 6, V(15, 15, 0))).cut(
            Part.makeCylinder(5, 6, V(45, 15, 0)))
        for name, shape, edges, radius in (
                ("opposite", box, corpus.edges_near(box, V(10, 0, 20)) +
                 corpus.edges_near(box, V(10, 20, 20)), 3.0),
                ("skew", box, corpus.edges_near(box, V(10, 0, 20)) +
                 corpus.edges_near(box, V(0, 10, 0)), 3.0),
                ("plate", plate, corpus.circle_edges(plate, 6, 5) +
                 corpus.edges_near(plate, V(30, 0, 6)), 1.0)):
            with self.subTest(shape=name):
                self._compare(corpus.Case(name, shape, edges, radius, name), "G2")

    def test_passes_of_a_mixed_vertex(self):
        # the L bracket's inner edge, then the convex edges around its end: the
        # second pass trims the faces the first pass left
        self._compare("l_bracket_corner", "G2")


class TestSharedEdges(unittest.TestCase):
    def test_planar_faces_hold_the_blends_own_edges(self):
        # no sewing: the contact edges of the blend are edges of the trimmed planes
        box = Part.makeBox(10, 10, 10)
        with mock.patch.object(assembly, "_sewn", side_effect=AssertionError("sewn")):
            result = round_edges(box, ["Edge1"], 1.0, "G2")
        blend = [f for f in result.Faces if f.Surface.TypeId == "Part::GeomBSplineSurface"]
        self.assertEqual(len(blend), 1)
        planes = [f for f in result.Faces if f.Surface.TypeId == "Part::GeomPlane"]
        for edge in blend[0].Edges:
            holders = [f for f in planes if any(e.isSame(edge) for e in f.Edges)]
            self.assertEqual(len(holders), 1)
        # every edge of the solid bounds exactly two faces
        for edge in result.Edges:
            count = sum(1 for f in result.Faces for e in f.Edges if e.isSame(edge))
            self.assertEqual(count, 2)

    def test_cut_edges_keep_their_curves(self):
        # the edges shortened at the contact points lie on the edges they replace
        box = Part.makeBox(10, 10, 10)
        result = round_edges(box, ["Edge1"], 1.0, "G2")
        for edge in result.Edges:
            if edge.Curve.TypeId != "Part::GeomLine":
                continue
            middle = edge.valueAt(0.5 * sum(edge.ParameterRange))
            point = Part.Vertex(middle)
            self.assertLess(min(e.distToShape(point)[0] for e in box.Edges), 1e-12)


class TestFallback(unittest.TestCase):
    def test_corner_patches_take_the_splitter(self):
        box = Part.makeBox(20, 20, 20)
        with mock.patch.object(assembly, "_assembled_directly",
                               side_effect=AssertionError("direct")):
            result = round_edges(box, corpus.at_vertex(box, FreeCAD.Vector(20, 20, 20)), 3.0,
                                 "G2")
        self.assertTrue(result.isValid())

    def test_refused_trim_falls_back_to_the_same_solid(self):
        case = _case("box_edge")
        reference, _ = _rounded(case, "G2", True)
        with mock.patch.object(direct_trim, "trimmed_faces",
                               side_effect=direct_trim.NotDirect("test")):
            result = round_edges(case.shape, case.edges, case.radius, "G2")
        self.assertTrue(result.isValid())
        self.assertAlmostEqual(result.Volume, reference.Volume, delta=1e-9 * reference.Volume)

    def test_contact_off_the_edge_is_refused(self):
        # a contact curve that does not end on the edge it meets: NotDirect, not a
        # wrong face
        box = Part.makeBox(10, 10, 10)
        captured = []
        original = assembly._assembled_directly

        def grab(shape, blends, oriented):
            captured.append((shape, blends, oriented, [list(b.pieces) for b in blends]))
            return original(shape, blends, oriented)

        with mock.patch.object(assembly, "_assembled_directly", side_effect=grab):
            round_edges(box, ["Edge1"], 1.0, "G2")
        shape, blends, oriented, pieces = captured[0]
        for b, p in zip(blends, pieces):
            b.pieces = p
        planar = [(e, f) for e, f in oriented if direct_trim.is_planar(f)]
        # the real contacts trim; moved along the face's normal by 1e-4 mm they do not
        faces = direct_trim.trimmed_faces(list(shape.Faces), blends, planar)
        self.assertEqual(len(faces), len(shape.Faces))
        edge, face = planar[0]
        u, v = face.Surface.parameter(edge.valueAt(edge.FirstParameter))
        moved = edge.copy()
        moved.translate(face.normalAt(u, v) * 1e-4)
        with self.assertRaises(direct_trim.NotDirect):
            direct_trim.trimmed_faces(list(shape.Faces), blends, [(moved, face)] + planar[1:])

    def test_not_planar_faces_are_refused(self):
        cylinder = Part.makeCylinder(5, 10)
        side = [f for f in cylinder.Faces if f.Surface.TypeId == "Part::GeomCylinder"][0]
        with self.assertRaises(direct_trim.NotDirect):
            direct_trim.trimmed_faces(list(cylinder.Faces), [], [(side.Edges[0], side)])


if __name__ == "__main__":
    unittest.main()
