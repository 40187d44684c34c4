# SPDX-License-Identifier: GPL-3.0-or-later
"""Rounded edges that meet at vertices (issue 6): corner patches (square and skewed),
miters, mixed vertices rounded pass by pass, and apexes (four or more faces).  The
corpus checks (corpus_checks.py) measure every new seam with the independent
checker; corner seams are held to the G2 limits like the blends' own."""

import importlib
import unittest

import FreeCAD
import Part
import numpy as np
from scipy.spatial import ConvexHull, HalfspaceIntersection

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


class SkewedCorners(unittest.TestCase):
    """G2 corners whose end sections meet skewed (in the corpus above: the prism's and
    the wedge's corners, every apex): the blends end flat to fourth order only there."""

    def test_flat_ends_only_where_skewed(self):
        box = corpus.Case("box", Part.makeBox(20, 20, 20), [], 3.0, "")
        box.edges = corpus.at_vertex(box.shape, FreeCAD.Vector(20, 20, 20))
        pyramid = corpus.apex_cases()[0]
        for case, flats in ((box, 0), (pyramid, 4 + 1)):
            with self.subTest(case=case.name):
                built = _blends(case)
                self.assertEqual(sum(1 for b in built if b.flats), flats)
                # a flat-ended blend has ten poles across, the others keep eight
                for b in built:
                    self.assertEqual(b.vb.count, 10 if b.flats else 8)


class SkewedCurvedCorners(CorpusChecks, unittest.TestCase):
    """Skewed corners whose skewed contact lies on a cylinder or a cone."""
    continuity = "G2"
    case_source = staticmethod(corpus.skewed_curved_cases)


class SkewedCurvedCornersG1(SkewedCurvedCorners):
    """The same in G1, rounded as in G2 (round_edges.py)."""
    continuity = "G1"


class SkewSolids(CorpusChecks, unittest.TestCase):
    """Every edge of a skew octahedron in G2: with the patches' speed off the sides at
    their collapsed corners left free, the curvature across one seam near it reached
    r dk 1.6e-3 at the checker's 64 samples (CornerPatch._anchor_collapsed_corner)."""
    continuity = "G2"
    case_source = staticmethod(corpus.skew_solid_cases)


def _blends(case):
    """The ChainBlends round_edges built for ``case`` (G2)."""
    module = importlib.import_module("DNurbsWorkbench.geometry.round_edges")
    seen = []
    plan_round = module._Plan.round

    def spy(plan):
        seen.extend(plan.blends)
        return plan_round(plan)
    module._Plan.round = spy
    try:
        module.round_edges(case.shape, case.edges, case.radius, "G2")
    finally:
        module._Plan.round = plan_round
    return seen


class ApexBlends(CorpusChecks, unittest.TestCase):
    """Four or more rounded edges of one kind at a vertex: n - 2 corner patches joined
    by blends between faces that share only the vertex (no face where the corner
    balls coincide).  The corners are skewed: in G2 their blends end flat to fourth
    order (flat_ends.py)."""
    continuity = "G2"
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

    # G2 (degree 11: cubic reparametrizations): largest curvature x r 4.4-18.4, against
    # 3.0 on a cube corner's G2 patch; collapsed at a narrower contact they reached
    # 11-360, with the blends' cubic terms left at the collapsed contact 43
    corner_degree = 11
    roundness = 25.0

    def test_corner_patches_stay_round(self):
        # the skewed corners' patches bend no more sharply than a few times the ball
        for case in self.cases:
            with self.subTest(case=case.name):
                new = corpus.new_faces(case.shape, self.result(case))
                corners = [f for f in new if f.Surface.UDegree == self.corner_degree]
                self.assertTrue(corners)
                for face in corners:
                    self.assertLess(_largest_curvature(face) * case.radius, self.roundness)


class ApexBlendsG1(ApexBlends):
    # a cube corner's G1 patch: 2.4 / r; collapsed at a narrow corner, or with the
    # blends' own G1 curvatures, they reached 19-200 / r
    continuity = "G1"
    corner_degree = 7
    roundness = 10.0

    def test_every_edge_near_the_rolling_ball(self):
        # rounding every edge of a convex solid by a rolling ball leaves the union of
        # the balls inside it: the solid shrunk by r, grown by r again, whose volume
        # the Steiner formula gives exactly (independent of any fillet code)
        case = [c for c in self.cases if c.name == "pyramid_all_edges"][0]
        ideal = case.shape.Volume - _opening_volume(case.shape, case.radius)
        ours = case.shape.Volume - self.result(case).Volume
        self.assertGreater(ours / ideal, 0.97)
        self.assertLess(ours / ideal, 1.08)


def _opening_volume(shape, radius):
    """Volume of the union of the balls of ``radius`` inside the convex polyhedron
    ``shape``: Steiner's formula V + A r + M r^2 + 4/3 pi r^3 for the shrunk polyhedron
    E (M: half the sum over E's edges of length x exterior angle)."""
    halfspaces = []
    for face in shape.Faces:
        u0, u1, v0, v1 = face.ParameterRange
        n = np.array(tuple(face.normalAt(0.5 * (u0 + u1), 0.5 * (v0 + v1))))
        halfspaces.append(np.r_[n, radius - n.dot(np.array(tuple(face.CenterOfMass)))])
    inside = np.array(tuple(shape.Solids[0].CenterOfMass))
    corners = HalfspaceIntersection(np.array(halfspaces), inside).intersections
    hull = ConvexHull(corners)
    planes = {}
    for simplex, equation in zip(hull.simplices, np.round(hull.equations, 9)):
        planes.setdefault(tuple(equation), set()).update(simplex)
    keys = list(planes)
    mean = 0.0
    for i, a in enumerate(keys):
        for b in keys[i + 1:]:
            common = list(planes[a] & planes[b])
            if len(common) >= 2:
                length = max(np.linalg.norm(corners[p] - corners[q])
                             for p in common for q in common)
                mean += 0.5 * length * np.arccos(np.clip(np.dot(a[:3], b[:3]), -1.0, 1.0))
    return hull.volume + hull.area * radius + mean * radius ** 2 + 4.0 / 3.0 * np.pi * radius ** 3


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
