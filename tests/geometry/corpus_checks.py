# SPDX-License-Identifier: GPL-3.0-or-later
"""The checks every rounding corpus goes through (a mixin: the test modules pair it
with unittest.TestCase and name the cases): validity, B-spline new faces, every
new seam measured by the independent checker against the limits, removed volume
against Part Fillet's, STEP round trip."""

import os
import tempfile

import Part

from DNurbsWorkbench.geometry import round_edges
from DNurbsWorkbench.geometry.continuity import shape_seams
from tests.geometry import corpus

GAP = 1e-7          # mm
ANGLE = 1e-4        # degrees
R_DK = 1e-3         # radius x |normal-curvature jump|, G2
# the D-NURBS section is a little fuller or flatter than the ball's arc (at the
# default fullness 0.87-1.02 of Part Fillet's removed volume on planar wedges)
VOLUME_BAND = (0.8, 1.25)


def chain_joint(solid, seam):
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


class CorpusChecks:
    """Mixin; ``case_source()`` gives the cases, ``continuity`` the mode."""
    continuity = "G2"
    case_source = staticmethod(corpus.cases)

    @classmethod
    def setUpClass(cls):
        cls.cases = cls.case_source()
        cls.results = {}
        for case in cls.cases:
            try:
                cls.results[case.name] = round_edges(case.shape, case.edges, case.radius,
                                                     cls.continuity, **case.options)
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

    def test_new_faces_are_bspline(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                new = corpus.new_faces(case.shape, solid)
                self.assertTrue(new)
                for face in new:
                    self.assertEqual(face.Surface.TypeId, "Part::GeomBSplineSurface")

    def test_seams(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                new = corpus.new_faces(case.shape, solid)
                seams = shape_seams(solid, new, samples=64, radius=case.radius)
                for s in seams:
                    self.assertLessEqual(s["gap"], GAP)
                smooth = [s for s in seams if s["smooth"]]
                self.assertTrue(smooth)
                for s in smooth:
                    self.assertLessEqual(s["angle"], ANGLE)
                    if self.continuity == "G2" and not chain_joint(solid, s):
                        self.assertLessEqual(s["r_dk"], R_DK)

    def test_removed_volume_near_occt(self):
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                edges = [case.shape.getElement(n) for n in case.edges]
                occt = case.shape.Volume - case.shape.makeFillet(case.radius, edges).Volume
                ours = case.shape.Volume - solid.Volume
                self.assertGreater(ours * occt, 0.0)          # both remove, or both add
                ratio = ours / occt
                self.assertGreater(ratio, VOLUME_BAND[0])
                self.assertLess(ratio, VOLUME_BAND[1])

    def test_step_round_trip(self):
        folder = tempfile.mkdtemp(prefix="dnurbs-round-")
        for case in self.cases:
            with self.subTest(case=case.name):
                solid = self.result(case)
                path = os.path.join(folder, case.name + ".step")
                solid.exportStep(path)
                back = Part.read(path)
                self.assertTrue(back.isValid())
                self.assertEqual(len(back.Solids), 1)
                self.assertAlmostEqual(back.Volume, solid.Volume, delta=1e-6 * solid.Volume)
