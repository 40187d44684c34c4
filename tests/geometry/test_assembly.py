# SPDX-License-Identifier: GPL-3.0-or-later
"""The rounded solid's B-rep: faces replaced in the base's own shell, blend faces cut
square to the spine taken as natural faces, each against the general route."""

import unittest
from unittest import mock

import FreeCAD
import Part

from DNurbsWorkbench.geometry import assembly, blend_faces, round_edges
from tests.geometry import corpus

V = FreeCAD.Vector


def _without_shortcuts(shape, edges, radius, continuity):
    """round_edges by the general route: a new shell of all faces, blends split."""
    with mock.patch.object(assembly, "_reshaped", return_value=None), \
            mock.patch.object(blend_faces, "_natural_face", return_value=None):
        return round_edges(shape, edges, radius, continuity)


class TestReplacedFaces(unittest.TestCase):
    def test_untouched_faces_are_the_base_faces(self):
        # no new shell: the faces away from the blend are the very faces of the base
        box = Part.makeBox(10, 10, 10)
        result = round_edges(box, ["Edge1"], 1.0, "G2")
        base = {f.hashCode() for f in box.Faces}
        kept = [f for f in result.Faces if f.hashCode() in base]
        self.assertEqual(len(kept), 2)
        self.assertEqual(len(result.Faces), 7)

    def test_same_solid_as_the_general_route(self):
        # a reversed face hosts the new faces on some of these (box faces alternate)
        for name in ("box_edge", "box_two_edges", "wedge_60", "notch_120", "cylinder_rim",
                     "pocket_floor", "cone_base"):
            case = {c.name: c for c in corpus.cases()}[name]
            for continuity in ("G1", "G2"):
                with self.subTest(case=name, continuity=continuity):
                    fast = round_edges(case.shape, case.edges, case.radius, continuity)
                    slow = _without_shortcuts(case.shape, case.edges, case.radius, continuity)
                    self.assertTrue(fast.isValid())
                    self.assertEqual(len(fast.Faces), len(slow.Faces))
                    self.assertAlmostEqual(fast.Volume, slow.Volume,
                                           delta=1e-9 * abs(slow.Volume))
                    self.assertAlmostEqual(fast.Area, slow.Area, delta=1e-9 * slow.Area)

    def test_faces_that_do_not_close_fall_back(self):
        box = Part.makeBox(10, 10, 10)
        result = round_edges(box, ["Edge1"], 1.0, "G1")
        base = {f.hashCode() for f in box.Faces}
        new = [f for f in result.Faces if f.hashCode() not in base]
        self.assertEqual(len(new), 5)
        # the result's faces put back into the box close up again ...
        self.assertTrue(assembly._reshaped(box, list(result.Faces)).isValid())
        # ... but with one new face missing the replaced shell would be open
        missing = [f for f in result.Faces if not f.isSame(new[0])]
        self.assertIsNone(assembly._reshaped(box, missing))
        # nothing replaced at all
        self.assertIsNone(assembly._reshaped(box, list(box.Faces)))


class TestSewnIntoTheSolid(unittest.TestCase):
    """Corner patches bring edges of their own: the faces are sewn and the sewn
    shell put into the base solid instead of a new shell and solid."""

    def test_same_solid_as_a_new_shell(self):
        for name in ("cube_corner", "box_top_edges", "quarter_cylinder_corner"):
            case = {c.name: c for c in corpus.vertex_cases()}[name]
            with self.subTest(case=name):
                calls = []
                original = assembly._sewn_into

                def spy(*args):
                    calls.append(original(*args))
                    return calls[-1]

                with mock.patch.object(assembly, "_sewn_into", side_effect=spy):
                    fast = round_edges(case.shape, case.edges, case.radius, "G2")
                self.assertTrue(calls and calls[-1] is not None)
                with mock.patch.object(assembly, "_sewn_into", return_value=None):
                    slow = round_edges(case.shape, case.edges, case.radius, "G2")
                self.assertTrue(fast.isValid())
                self.assertEqual(len(fast.Solids), 1)
                self.assertTrue(fast.Shells[0].isClosed())
                self.assertEqual(len(fast.Faces), len(slow.Faces))
                self.assertEqual(len(fast.Edges), len(slow.Edges))
                self.assertAlmostEqual(fast.Volume, slow.Volume, delta=1e-9 * slow.Volume)
                self.assertAlmostEqual(fast.Area, slow.Area, delta=1e-9 * slow.Area)

    def test_open_sewing_falls_back(self):
        # sewing that leaves the shell open: the pieces are put back and a new shell
        # (Part.Shell sews with ShapeUpgrade's defaults) makes the same solid
        case = {c.name: c for c in corpus.vertex_cases()}["cube_corner"]
        reference = round_edges(case.shape, case.edges, case.radius, "G2")
        with mock.patch.object(assembly, "_sewn", side_effect=assembly.RoundError("open")):
            result = round_edges(case.shape, case.edges, case.radius, "G2")
        self.assertTrue(result.isValid())
        self.assertAlmostEqual(result.Volume, reference.Volume, delta=1e-9 * reference.Volume)
        box = Part.makeBox(10, 10, 10)
        self.assertIsNone(assembly._sewn_into(Part.Compound([box, box.copy()]), [], [], []))


def _natural_faces(shape, edges):
    """round_edges on ``shape``, with what each _natural_face call returned."""
    calls = []
    original = blend_faces._natural_face

    def spy(*args):
        calls.append(original(*args))
        return calls[-1]

    with mock.patch.object(blend_faces, "_natural_face", side_effect=spy):
        result = round_edges(shape, edges, 1.0, "G2")
    return result, calls


class TestNaturalBlendFace(unittest.TestCase):
    def test_oblique_end_face_is_split(self):
        # an end face oblique to the edge cuts the blend off the isoline: no natural face
        prism = corpus.prism([(0, 0), (20, 0), (26, 10), (0, 10)], 10)
        result, calls = _natural_faces(prism, corpus.edges_near(prism, V(10, 0, 10)))
        self.assertTrue(result.isValid())
        self.assertEqual(calls, [None])

    def test_square_ends_make_the_natural_face(self):
        _, calls = _natural_faces(Part.makeBox(10, 10, 10), ["Edge1"])
        self.assertEqual(len(calls), 1)
        self.assertIsNotNone(calls[0])
        self.assertEqual(len(calls[0].Edges), 4)


if __name__ == "__main__":
    unittest.main()
