# SPDX-License-Identifier: GPL-3.0-or-later
"""The B-rep side of the free-form deformation (geometry/_ffd_brep, _ffd_records,
_ffd_shape): BREP text read and written back, geometry records evaluated, and a
shape sent through the general (approximating) path.

References: OpenCASCADE itself (importBrepFromString, isValid, value() of the
original curves and surfaces), and the solver's point-by-point volume.
"""

import unittest

import FreeCAD
import numpy as np
import Part

import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry import _ffd_brep as brep
from DNurbsWorkbench.geometry import _ffd_records as records
from DNurbsWorkbench.geometry._ffd_lattice import Lattice, deform
from DNurbsWorkbench.geometry._ffd_map import DeformationMap
from DNurbsWorkbench.geometry._ffd_shape import deform_brep
from tests.geometry.test_ffd import bounds, corpus, face_samples, vertices


def read_back(text):
    shape = Part.Shape()
    shape.importBrepFromString(text)
    return shape


class BrepTextTest(unittest.TestCase):

    def test_round_trip_keeps_every_shape(self):
        for name, shape in corpus():
            for source in (shape, shape.toNurbs()):
                out = read_back(brep.write(brep.parse(source.exportBrepToString())))
                self.assertTrue(out.isValid(), name)
                self.assertEqual(out.ShapeType, source.ShapeType, name)
                for what in ("Faces", "Edges", "Vertexes"):
                    self.assertEqual(len(getattr(out, what)), len(getattr(source, what)), name)
                self.assertAlmostEqual(out.Volume, source.Volume, delta=1e-9 * abs(source.Volume), msg=name)

    def test_locations_are_read_as_matrices(self):
        shape = corpus()[-1][1]  # the placed cylinder
        parsed = brep.parse(shape.toNurbs().exportBrepToString())
        M = np.array(shape.Placement.toMatrix().A).reshape(4, 4)
        self.assertTrue(any(np.abs(L - M).max() < 1e-12 for L in parsed["locations"]))

    def test_bad_text_is_refused(self):
        from DNurbsWorkbench.geometry._ffd_errors import FFDFailure
        with self.assertRaises(FFDFailure):
            brep.parse("no shape here")
        text = Part.makeBox(1, 2, 3).exportBrepToString()
        with self.assertRaises(FFDFailure):
            brep.parse(text[:len(text) // 2])


class RecordsTest(unittest.TestCase):
    """The vectorized evaluation of the records against OCCT's value()."""

    def test_surfaces_and_curves_match_occt_also_past_a_period(self):
        for name, shape in corpus()[:5]:  # no locations: records and faces share coordinates
            nurbs = shape.toNurbs()
            parsed = brep.parse(nurbs.exportBrepToString())
            evaluators = [records.BSplineSurfaceRecord(t) for t in parsed["surfaces"]]
            for face in nurbs.Faces:
                s = face.Surface
                u0, u1, v0, v1 = face.ParameterRange
                us = np.linspace(u0 - 1.0, u1 + 1.0, 9) if s.isUPeriodic() else np.linspace(u0, u1, 9)
                vs = np.linspace(v0 - 1.0, v1 + 1.0, 7) if s.isVPeriodic() else np.linspace(v0, v1, 7)
                ref = np.array([[list(s.value(u, v)) for v in vs] for u in us])
                best = min(np.abs(e.grid(us, vs) - ref).max() for e in evaluators)
                self.assertLess(best, 1e-12 * (1 + np.abs(ref).max()), name)
            curves = [records.curve3d(t) for t in parsed["curves"]]
            for edge in nurbs.Edges:
                if edge.Degenerated:
                    continue
                c = edge.Curve
                a, b = edge.FirstParameter, edge.LastParameter
                ts = np.linspace(a - 1.0, b + 1.0, 11) if c.isPeriodic() else np.linspace(a, b, 11)
                ref = np.array([list(c.value(t)) for t in ts])
                best = min(np.abs(e.values(ts) - ref).max() for e in curves)
                self.assertLess(best, 1e-12 * (1 + np.abs(ref).max()), name)


class GeneralPathTest(unittest.TestCase):
    """deform_brep on its own (ffd applies affine maps exactly and skips it)."""

    def zero_map(self, shape):
        lo, hi = bounds(shape)
        lat = Lattice(lo, hi, (4, 4, 4), (2, 2, 2))
        return DeformationMap(lat, np.zeros(lat.counts + (3,)))

    def test_identity_map_reproduces_the_shape(self):
        for name, shape in corpus():
            out, report = deform_brep(shape, self.zero_map(shape), 1e-5)
            self.assertTrue(out.isValid(), name)
            np.testing.assert_allclose(vertices(out), vertices(shape), atol=1e-9, err_msg=name)
            self.assertLessEqual(report["deviation"], 1e-5, name)
            for face_in, face_out in zip(shape.Faces, out.Faces):
                for _, p in face_samples(face_in, 2):
                    self.assertLess(out.distToShape(Part.Vertex(FreeCAD.Vector(*p)))[0], 1e-5, name)
            # (no volume comparison: OCCT integrates volumes of B-spline faces only to ~1e-3)
            for solid in out.Solids:
                self.assertTrue(solid.isClosed(), name)
                self.assertGreater(solid.Volume, 0, name)

    def test_compound_of_two_placements_of_one_solid(self):
        # One TShape placed twice: the instances become two solids, deformed apart.
        cyl = Part.makeCylinder(2, 6)
        compound = Part.Compound([cyl, cyl.translated(FreeCAD.Vector(8, 0, 0))])
        lo, hi = bounds(compound)
        lat = Lattice(lo, hi, (5, 3, 3), (2, 2, 2), held=("zmin",))
        d, _ = deform(lat, S, S.Material(tension=1.0, rigidity=0.1), [((8.0, 0.0, 6.0), (8.0, 0.0, 8.0), 50.0)],
                      ("zmin",))
        out, report = deform_brep(compound, DeformationMap(lat, d), 1e-3)
        self.assertTrue(out.isValid())
        self.assertEqual(len(out.Solids), 2)
        volumes = sorted(s.Volume for s in out.Solids)
        self.assertGreater(volumes[1] - volumes[0], 1.0)  # the pulled one grew more
        self.assertLessEqual(report["deviation"], 1e-3)


if __name__ == "__main__":
    unittest.main()
