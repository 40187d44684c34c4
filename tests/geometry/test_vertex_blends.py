# SPDX-License-Identifier: GPL-3.0-or-later
"""Rounded edges that meet at vertices (issue 6): corner patches, miters, mixed
vertices rounded pass by pass, and apexes (four or more faces).  The corpus checks (corpus_checks.py) measure every
new seam with the independent checker; corner seams are held to the G2 limits like
the blends' own."""

import unittest

import numpy as np

from tests.geometry import corpus
from tests.geometry.corpus_checks import CorpusChecks


class VertexBlends(CorpusChecks, unittest.TestCase):
    continuity = "G2"
    case_source = staticmethod(corpus.vertex_cases)

    def test_same_faces_as_occt(self):
        # one corner patch per box corner, no face where a miter is (before or past
        # the vertex): as Part Fillet
        for name in ("cube_corner", "box_all_edges", "box_top_edges", "l_bracket_outer_front",
                     "block_base_edges", "block_all_edges", "l_side_corners",
                     "box_boss_all_edges", "l_all_edges", "bracket_all_edges"):
            case = [c for c in self.cases if c.name == name][0]
            with self.subTest(case=name):
                edges = [case.shape.getElement(n) for n in case.edges]
                occt = case.shape.makeFillet(case.radius, edges)
                self.assertEqual(len(self.result(case).Faces), len(occt.Faces))


class VertexBlendsG1(VertexBlends):
    continuity = "G1"


class ApexBlendsG1(CorpusChecks, unittest.TestCase):
    """Four or more rounded edges of one kind at a vertex: n - 2 corner patches joined
    by blends between faces that share only the vertex (no face where the corner
    balls coincide).  G1 only: G2 is refused there (test_round_errors.py)."""
    continuity = "G1"
    case_source = staticmethod(corpus.apex_cases)

    def test_corners_and_crossings(self):
        # new faces: a blend per edge, n - 2 corner patches, a blend per diagonal of
        # the faces' cycle where its two corner balls differ
        expected = {"pyramid_apex": 4 + 2, "pyramid_apex_offset": 4 + 2 + 1,
                    "pyramid_apex_oblong": 4 + 2 + 1, "pentagonal_apex": 5 + 3 + 2,
                    "hexagonal_apex": 6 + 4, "pyramid_all_edges": 8 + 2 + 4,
                    "pyramid_pit_bottom": 4 + 2 + 1}
        for case in self.cases:
            with self.subTest(case=case.name):
                new = corpus.new_faces(case.shape, self.result(case))
                self.assertEqual(len(new), expected[case.name])

    def test_corner_patches_stay_round(self):
        # the skewed corners' patches bend no more sharply than a few times the ball
        # (a cube corner's G1 patch: 2.4 / r; collapsed at a narrow corner, or with
        # the blends' own G1 curvatures, they reached 19-200 / r)
        for case in self.cases:
            with self.subTest(case=case.name):
                new = corpus.new_faces(case.shape, self.result(case))
                corners = [f for f in new if f.Surface.UDegree == 7]
                self.assertTrue(corners)
                for face in corners:
                    self.assertLess(_largest_curvature(face) * case.radius, 10.0)


def _largest_curvature(face, count=21):
    """Largest |principal curvature| on a grid (off the collapsed side u = 0)."""
    u0, u1, v0, v1 = face.ParameterRange
    worst = 0.0
    for u in np.linspace(u0 + 0.02 * (u1 - u0), u1, count):
        for v in np.linspace(v0, v1, count):
            for which in ("Max", "Min"):
                worst = max(worst, abs(face.Surface.curvature(u, v, which)))
    return worst


if __name__ == "__main__":
    unittest.main()
