# SPDX-License-Identifier: GPL-3.0-or-later
"""features/fit.py: the surface-fit feature in a real document.

Distances of the points to the feature's face are measured with
OpenCASCADE's distToShape, independently of the fit's own report.
"""

import unittest

import FreeCAD
import numpy as np
import Part
import Points

import DNurbsWorkbench as dn
from DNurbsWorkbench.geometry import _fit_samples as samples

from tests.support.documents import DocumentTestMixin


def cloud_points(cloud):
    """The points as the cloud holds them (Points stores single precision)."""
    return np.array([(p.x, p.y, p.z) for p in cloud.Points.Points])


def occt_distances(shape, points):
    return np.array([Part.Vertex(FreeCAD.Vector(*map(float, p))).distToShape(shape)[0] for p in points])


class FitFeatureTest(DocumentTestMixin, unittest.TestCase):
    def add_cloud(self, data, name="Cloud"):
        cloud = self.doc.addObject("Points::Feature", name)
        kernel = Points.Points()
        kernel.addPoints([FreeCAD.Vector(*map(float, p)) for p in data])
        cloud.Points = kernel
        self.doc.recompute()
        return cloud

    def test_fit_of_a_point_cloud_reports_what_it_achieved(self):
        data = samples.noisy_scan(1500, noise=0.2, seed=4)
        cloud = self.add_cloud(data)
        fit = dn.makeFit(cloud, poles=(9, 9), degree=(3, 3), c="gcv")
        self.assertTrue(fit.isValid(), fit.getStatusString())
        d = occt_distances(fit.Shape, cloud_points(cloud))
        self.assertAlmostEqual(fit.Rms.Value, np.sqrt(np.mean(d ** 2)), delta=1e-6)
        self.assertAlmostEqual(fit.MaxDeviation.Value, d.max(), delta=1e-6)
        self.assertEqual(fit.PointCount, 1500)
        self.assertGreater(fit.ChosenC, 0)
        self.assertGreater(fit.EffectiveParameters, 5)
        self.assertGreater(fit.Energy, 0)
        for name in ("Rms", "MaxDeviation", "Energy", "ChosenC", "Status"):
            self.assertIn("ReadOnly", fit.getEditorMode(name))
        self.assertIn("GCV", fit.Status)

    def test_recomputes_when_the_points_or_properties_change(self):
        data = samples.convex_concave_19()
        cloud = self.add_cloud(data)
        fit = dn.makeFit(cloud, c=100.0)
        rms_soft = fit.Rms.Value
        fit.SpringConstant = 1e6
        self.doc.recompute()
        self.assertLess(fit.Rms.Value, 0.1 * rms_soft)
        moved = data + np.array([0.0, 0.0, 5.0])
        kernel = Points.Points()
        kernel.addPoints([FreeCAD.Vector(*map(float, p)) for p in moved])
        cloud.Points = kernel
        self.doc.recompute()
        moved = cloud_points(cloud)
        self.assertLess(occt_distances(fit.Shape, moved).max(), 10 * fit.Rms.Value + 1e-6)
        fit.Mode = "Interpolate"
        self.doc.recompute()
        self.assertLess(occt_distances(fit.Shape, moved).max(), 1e-9)
        self.assertEqual(fit.ChosenC, 0.0)

    def test_mesh_and_shape_sources(self):
        import Mesh
        data = samples.noisy_scan(300, noise=0.1, seed=2)
        mesh = Mesh.Mesh()
        for i in range(0, 297, 3):
            mesh.addFacet(*[FreeCAD.Vector(*map(float, data[i + k])) for k in range(3)])
        m = self.doc.addObject("Mesh::Feature", "Scan")
        m.Mesh = mesh
        m.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 50), FreeCAD.Rotation())
        compound = self.doc.addObject("Part::Feature", "Vertices")
        compound.Shape = Part.Compound([Part.Vertex(FreeCAD.Vector(*map(float, p))) for p in data[:297]])
        self.doc.recompute()
        a, b = dn.makeFit(m, poles=(6, 6), degree=(3, 3)), dn.makeFit(compound, poles=(6, 6), degree=(3, 3))
        self.assertTrue(a.isValid() and b.isValid())
        # the mesh's placement applies: the fit sits 50 mm higher
        # The mesh's placement applies: its fit lies on the points 50 mm higher.
        lifted = data[:297] + np.array([0.0, 0.0, 50.0])
        self.assertLess(occt_distances(a.Shape, lifted).max(), 5 * a.Rms.Value + 1e-9)
        self.assertLess(occt_distances(b.Shape, data[:297]).max(), 5 * b.Rms.Value + 1e-9)
        self.assertAlmostEqual(a.Rms.Value, b.Rms.Value, delta=0.01 * b.Rms.Value)

    def test_bad_input_makes_the_feature_invalid_with_the_reason(self):
        cloud = self.add_cloud([(0, 0, 0), (1, 1, 1), (2, 2, 2), (3, 3, 3)])
        fit = dn.makeFit(cloud)
        self.assertFalse(fit.isValid())
        self.assertIn("one line", fit.Status)
        good = self.add_cloud(samples.hemisphere_19(), "Good")
        fit.Source = good
        self.doc.recompute()
        self.assertTrue(fit.isValid(), fit.getStatusString())
        last = fit.Shape.copy()
        fit.DegreeU = 9
        self.doc.recompute()
        self.assertFalse(fit.isValid())
        self.assertIn("degree", fit.Status)
        self.assertTrue(fit.Shape.isSame(last) or fit.Shape.isPartner(last) or
                        abs(fit.Shape.Area - last.Area) < 1e-9)  # the last good shape stays
        with self.assertRaises(ValueError):
            dn.makeFit(None)
        with self.assertRaises(ValueError):
            dn.makeFit(good, c="soft")

    def test_survives_save_and_reopen(self):
        data = samples.hemisphere_19()
        cloud = self.add_cloud(data)
        fit = dn.makeFit(cloud, c=1e5)
        area, rms = fit.Shape.Area, fit.Rms.Value
        self.save_and_reopen()
        fit = self.doc.getObject("Fit")
        self.assertEqual(type(fit.Proxy).__name__, "DNurbsFit")
        self.assertAlmostEqual(fit.Shape.Area, area, delta=1e-9 * area)
        self.assertAlmostEqual(fit.SpringConstant, 1e5)
        fit.touch()
        self.doc.recompute()
        self.assertTrue(fit.isValid(), fit.getStatusString())
        self.assertAlmostEqual(fit.Rms.Value, rms, delta=1e-9)
        self.assertAlmostEqual(fit.Shape.Area, area, delta=1e-7 * area)

    def test_initial_face(self):
        data = samples.noisy_scan(400, noise=0.05, seed=3)
        cloud = self.add_cloud(data)
        plane = self.doc.addObject("Part::Feature", "Plane")
        plane.Shape = Part.makePlane(200, 200, FreeCAD.Vector(-100, -100, 0))
        self.doc.recompute()
        fit = dn.makeFit(cloud, poles=(8, 8), degree=(3, 3))
        fit.InitialFace = (plane, ["Face1"])
        self.doc.recompute()
        self.assertTrue(fit.isValid(), fit.getStatusString())
        self.assertLess(fit.Rms.Value, 0.1)
        fit.InitialFace = (plane, ["Face7"])
        self.doc.recompute()
        self.assertFalse(fit.isValid())
        self.assertIn("Face7", fit.Status)


if __name__ == "__main__":
    unittest.main()
