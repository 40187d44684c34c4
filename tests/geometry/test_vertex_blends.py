# SPDX-License-Identifier: GPL-3.0-or-later
"""Rounded edges that meet at vertices (issue 6): corner patches, miters and mixed
vertices rounded pass by pass.  Every new seam is measured by the independent
checker; corner seams are held to the G2 limits like the blends' own."""

import unittest

import Part

from DNurbsWorkbench.geometry import round_edges
from DNurbsWorkbench.geometry.continuity import shape_seams
from tests.geometry import corpus
from tests.geometry.test_round_edges import ANGLE, GAP, R_DK, VOLUME_BAND


class VertexBlends(unittest.TestCase):
    continuity = "G2"

    @classmethod
    def setUpClass(cls):
        cls.cases = corpus.vertex_cases()
        cls.results = {}
        for case in cls.cases:
            try:
                cls.results[case.name] = round_edges(case.shape, case.edges, case.radius,
                                                     cls.continuity)
            except ValueError as exc:
                cls.results[case.name] = exc

    def result(self, case):
        out = self.results[case.name]
        if isinstance(out, Exception):
            self.fail("%s (%s): %s" % (case.name, case.kind, out))
        return out

    def test_valid_closed_solid(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                self.assertTrue(solid.isValid())
                self.assertEqual(len(solid.Solids), 1)
                self.assertEqual(len(solid.Shells), 1)
                self.assertTrue(solid.Shells[0].isClosed())

    def test_seams(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                new = corpus.new_faces(case.shape, solid)
                self.assertTrue(all(f.Surface.TypeId == "Part::GeomBSplineSurface" for f in new))
                seams = shape_seams(solid, new, samples=64, radius=case.radius)
                for s in seams:
                    self.assertLessEqual(s["gap"], GAP)
                smooth = [s for s in seams if s["smooth"]]
                self.assertTrue(smooth)
                for s in smooth:
                    self.assertLessEqual(s["angle"], ANGLE)
                    if self.continuity == "G2" and not _chain_joint(solid, s, new):
                        self.assertLessEqual(s["r_dk"], R_DK)

    def test_removed_volume_near_occt(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                edges = [case.shape.getElement(n) for n in case.edges]
                occt = case.shape.Volume - case.shape.makeFillet(case.radius, edges).Volume
                ratio = (case.shape.Volume - solid.Volume) / occt
                self.assertGreater(ratio, VOLUME_BAND[0])
                self.assertLess(ratio, VOLUME_BAND[1])

    def test_same_faces_as_occt_on_boxes(self):
        # one corner patch per box corner, no face where a miter is: as Part Fillet
        for name in ("cube_corner", "box_all_edges", "box_top_edges"):
            case = [c for c in self.cases if c.name == name][0]
            with self.subTest(case=name):
                edges = [case.shape.getElement(n) for n in case.edges]
                occt = case.shape.makeFillet(case.radius, edges)
                self.assertEqual(len(self.result(case).Faces), len(occt.Faces))


def _chain_joint(solid, seam, new):
    """True for a seam between two pieces of one tangent chain's blend (a line running
    into an arc: G1 only, see round_edges): both faces lie on the same surface.  Not
    for corner seams, nor where a later pass's blend meets an earlier one."""
    a, b = (solid.Faces[i - 1].Surface for i in seam["faces"])
    if a.TypeId != "Part::GeomBSplineSurface" or b.TypeId != a.TypeId:
        return False
    if (a.NbUPoles, a.NbVPoles) != (b.NbUPoles, b.NbVPoles):
        return False
    return all(a.getPole(i, j).distanceToPoint(b.getPole(i, j)) < 1e-12
               for i in (1, a.NbUPoles) for j in (1, a.NbVPoles))


class VertexBlendsG1(VertexBlends):
    continuity = "G1"


if __name__ == "__main__":
    unittest.main()
