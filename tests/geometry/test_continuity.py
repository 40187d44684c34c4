# SPDX-License-Identifier: GPL-3.0-or-later
"""The seam checker on shapes whose continuity is known exactly."""

import math
import unittest

import FreeCAD
import Part

from DNurbsWorkbench.geometry.continuity import seam_continuity, shape_seams

V = FreeCAD.Vector


def stadium(radius=4.0, length=10.0, height=6.0):
    """A prism whose profile is a rectangle with a half disc: plane faces run
    tangentially into a cylinder of ``radius`` (curvature jump 1/radius)."""
    r = radius
    edges = [Part.makeLine(V(0, 0, 0), V(length, 0, 0)),
             Part.Arc(V(length, 0, 0), V(length + r, r, 0), V(length, 2 * r, 0)).toShape(),
             Part.makeLine(V(length, 2 * r, 0), V(0, 2 * r, 0)),
             Part.makeLine(V(0, 2 * r, 0), V(0, 0, 0))]
    return Part.Face(Part.Wire(edges)).extrude(V(0, 0, height))


class TestOnOpenCascadeFillet(unittest.TestCase):
    """A rolling-ball fillet on a box edge: G1, and r * dk = 1 exactly at both planes."""

    def test_box_fillet(self):
        box = Part.makeBox(10, 10, 10)
        edge = [e for e in box.Edges if (e.CenterOfMass - V(5, 0, 10)).Length < 1e-9][0]
        for radius in (1.0, 2.5):
            filleted = box.makeFillet(radius, [edge])
            blend = [f for f in filleted.Faces if "Cylinder" in f.Surface.TypeId]
            seams = [s for s in shape_seams(filleted, blend, radius=radius) if s["smooth"]]
            self.assertEqual(len(seams), 2)
            for s in seams:
                self.assertLess(s["gap"], 1e-9)
                self.assertLess(s["angle"], 1e-9)
                self.assertAlmostEqual(s["r_dk"], 1.0, places=9)

    def test_sharp_end_edges_are_not_compared(self):
        box = Part.makeBox(10, 10, 10)
        edge = [e for e in box.Edges if (e.CenterOfMass - V(5, 0, 10)).Length < 1e-9][0]
        filleted = box.makeFillet(2.0, [edge])
        blend = [f for f in filleted.Faces if "Cylinder" in f.Surface.TypeId]
        sharp = [s for s in shape_seams(filleted, blend, radius=2.0) if not s["smooth"]]
        self.assertEqual(len(sharp), 2)
        for s in sharp:
            self.assertAlmostEqual(s["angle"], 90.0, places=6)
            self.assertIsNone(s["r_dk"])


class TestOnTangentFaces(unittest.TestCase):
    def test_plane_into_cylinder(self):
        radius = 4.0
        solid = stadium(radius)
        cylinder = [f for f in solid.Faces if "Cylinder" in f.Surface.TypeId][0]
        seams = shape_seams(solid, [cylinder], radius=radius)
        smooth = [s for s in seams if s["smooth"]]
        self.assertEqual(len(smooth), 2)
        for s in smooth:
            self.assertLess(s["gap"], 1e-9)
            self.assertLess(s["angle"], 1e-9)
            self.assertAlmostEqual(s["r_dk"], 1.0, places=9)
            # the convex cylinder bends away from its outward normal: kappa = -1/R
            kappas = sorted([s["kappa_a"][0], s["kappa_b"][0]])
            self.assertAlmostEqual(kappas[0], -1.0 / radius, places=9)
            self.assertAlmostEqual(kappas[1], 0.0, places=12)

    def test_curvature_along_a_cylinder_generator_is_zero(self):
        # across a seam running round the cylinder (a circle), the cross direction
        # is the generator: both sides have zero normal curvature there
        solid = Part.makeCylinder(5, 4).fuse(Part.makeCylinder(5, 6, V(0, 0, 4)))
        self.assertEqual(len(solid.Solids), 1)
        circle = [e for e in solid.Edges if e.isClosed() and abs(e.CenterOfMass.z - 4) < 1e-9][0]
        faces = solid.ancestorsOfType(circle, Part.Face)
        s = seam_continuity(circle, faces[0], faces[1], radius=5.0)
        self.assertTrue(s["smooth"])
        self.assertLess(s["gap"], 1e-9)
        self.assertLess(s["r_dk"], 1e-9)
        for k in s["kappa_a"]:
            self.assertAlmostEqual(k, 0.0, places=9)


if __name__ == "__main__":
    unittest.main()
