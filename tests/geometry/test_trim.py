# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/trim.py: trimmed D-NURBS faces from every kind of loop, and clear errors.

Areas are checked against the analytic areas of the trimmed regions on flat
patches whose (u, v) -> (x, y) map is linear (Greville poles), so the face's
area is the region's area times the map's constant Jacobian.
"""
import math
import unittest

import numpy as np

import FreeCAD
import Part

import DNurbsWorkbench as dn
import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry import trim
from DNurbsWorkbench.geometry.trim_fig1 import circular_trim_curve, flat_patch, linear_trim_curve

V2 = FreeCAD.Base.Vector2d
SIZE, KNOTS = 100.0, 4.0  # flat patch 100 mm x 100 mm over (u, v) in [0, 4]^2
JACOBIAN = (SIZE / KNOTS) ** 2
TRIANGLE = ((0.4, 0.4), (3.6, 0.9), (1.5, 3.5))
TRIANGLE_AREA = 0.5 * abs((3.6 - 0.4) * (3.5 - 0.4) - (0.9 - 0.4) * (1.5 - 0.4))
ANNULUS = ((2.0, 2.1), 1.7, 0.6)
ANNULUS_AREA = math.pi * (1.7 ** 2 - 0.6 ** 2)


def patch():
    return flat_patch(7, SIZE, KNOTS)


def segments(points):
    return [Part.Geom2d.Line2dSegment(V2(*points[k]), V2(*points[(k + 1) % len(points)]))
            for k in range(len(points))]


def circle2d(center, radius):
    return Part.Geom2d.Circle2d(V2(*center), radius)


@unittest.skipUnless(S.available(), "solver not built")
class TrimmedFaceTest(unittest.TestCase):
    def check_face(self, face, area, holes):
        self.assertTrue(face.isValid())
        self.assertEqual(len(face.Wires), 1 + holes)
        self.assertLess(abs(face.Area - area) / area, 1e-6)
        self.assertEqual(type(face.Surface).__name__, "BSplineSurface")

    def test_annulus_from_part_circles(self):
        center, r_out, r_in = ANNULUS
        face = dn.trimmed_patch(patch(), [circle2d(center, r_out), circle2d(center, r_in)])
        self.check_face(face, ANNULUS_AREA * JACOBIAN, holes=1)

    def test_annulus_from_dnurbs_circles_of_25_control_points(self):
        center, r_out, r_in = ANNULUS
        loops = [circular_trim_curve(center, r_out), circular_trim_curve(center, r_in)]
        self.assertEqual([c.ncp for c in loops], [25, 25])
        self.check_face(dn.trimmed_patch(patch(), loops), ANNULUS_AREA * JACOBIAN, holes=1)

    def test_triangle_from_segments_and_from_linear_dnurbs_curves(self):
        lines = [linear_trim_curve(TRIANGLE[k], TRIANGLE[(k + 1) % 3]) for k in range(3)]
        self.assertEqual([c.ncp for c in lines], [4, 4, 4])
        for loop in (segments(TRIANGLE), lines, np.array(TRIANGLE)):
            with self.subTest(type(loop[0]).__name__):
                self.check_face(dn.trimmed_patch(patch(), [loop]), TRIANGLE_AREA * JACOBIAN, holes=0)

    def test_orientation_and_order_of_the_given_curves_do_not_matter(self):
        center, r_out, r_in = ANNULUS
        outer = circle2d(center, r_out)
        outer.reverse()  # clockwise
        sides = segments(TRIANGLE)
        for c in sides[1:]:
            c.reverse()      # chained backwards: fixed up curve by curve
        small = [(1.6, 1.3), (2.0, 1.3), (1.8, 1.6)]
        face = dn.trimmed_patch(patch(), [sides, segments(small)[::-1]])
        small_area = 0.5 * abs((2.0 - 1.6) * (1.6 - 1.3) - 0)
        self.check_face(face, (TRIANGLE_AREA - small_area) * JACOBIAN, holes=1)
        self.check_face(dn.trimmed_patch(patch(), [outer, circle2d(center, r_in)]),
                        ANNULUS_AREA * JACOBIAN, holes=1)

    def test_bsplines_ellipses_and_arcs_chain_into_a_loop(self):
        arc = Part.Geom2d.ArcOfCircle2d(circle2d((2.0, 2.0), 1.5), 0.0, math.pi)  # upper half
        line = Part.Geom2d.Line2dSegment(V2(0.5, 2.0), V2(3.5, 2.0))
        ellipse = Part.Geom2d.Ellipse2d(V2(2.4, 2.6), V2(2.0, 2.8), V2(2.0, 2.6))  # 0.4 x 0.2 hole
        spline = Part.Geom2d.BSplineCurve2d()
        spline.interpolate(Points=[V2(1.2, 2.3), V2(1.5, 2.2), V2(1.4, 2.5)], PeriodicFlag=True)
        face = dn.trimmed_patch(patch(), [[arc, line], ellipse])
        self.check_face(face, (0.5 * math.pi * 1.5 ** 2 - math.pi * 0.4 * 0.2) * JACOBIAN, holes=1)
        face = dn.trimmed_patch(patch(), [[arc, line], spline])
        self.assertTrue(face.isValid())
        self.assertEqual(len(face.Wires), 2)

    def test_a_face_brings_its_own_loops(self):
        plate = Part.makePlane(80.0, 60.0)
        hole = Part.Face(Part.Wire(Part.makeCircle(15.0, FreeCAD.Vector(30.0, 25.0, 0))))
        face = plate.cut(hole).Faces[0]
        out = dn.trimmed_patch(face)
        self.check_face(out, 80.0 * 60.0 - math.pi * 15.0 ** 2, holes=1)

    def test_sketch_loops_mapped_onto_the_domain(self):
        doc = FreeCAD.newDocument("TrimSketch")
        self.addCleanup(FreeCAD.closeDocument, doc.Name)
        sketch = doc.addObject("Sketcher::SketchObject", "Sketch")
        sketch.Placement = FreeCAD.Placement(FreeCAD.Vector(10, -5, 3), FreeCAD.Rotation(30, 10, 0))
        corners = [(0.1, 0.1), (0.9, 0.1), (0.9, 0.8), (0.1, 0.8)]  # in the unit square
        for k in range(4):
            a, b = corners[k], corners[(k + 1) % 4]
            sketch.addGeometry(Part.LineSegment(FreeCAD.Vector(*a, 0), FreeCAD.Vector(*b, 0)))
        sketch.addGeometry(Part.Circle(FreeCAD.Vector(0.5, 0.45, 0), FreeCAD.Vector(0, 0, 1), 0.2))
        doc.recompute()
        loops = trim.sketch_loops(sketch, domain=((0, 0), (KNOTS, KNOTS)), mapping="unit square")
        self.assertEqual(len(loops), 2)
        face = dn.trimmed_patch(patch(), loops)
        unit = SIZE * SIZE  # the unit square covers the whole patch
        # the circle becomes a circle of radius 0.2 x 4 in (u, v): the map has equal scales
        self.check_face(face, (0.8 * 0.7 - math.pi * 0.2 ** 2) * unit, holes=1)

    def test_a_periodic_surface_trimmed_inside_one_period(self):
        cylinder = Part.makeCylinder(10.0, 40.0).Faces[0]
        window = np.array([[1.0, 5.0], [3.0, 5.0], [3.0, 30.0], [1.0, 30.0]])
        face = dn.trimmed_patch(cylinder, [window])
        self.assertTrue(face.isValid())
        # u is the NURBS circle's parameter, not the angle: the window spans a bit less
        # than 2 rad of the 10 mm radius, 25 mm high
        self.assertLess(abs(face.Area - 2.0 * 10.0 * 25.0) / 500.0, 0.02)
        for u, v in ((1.2, 6.0), (2.9, 29.0)):
            point = face.Surface.value(u, v)
            self.assertAlmostEqual(math.hypot(point.x, point.y), 10.0, places=9)

    def test_deformed_trimmed_patch_stays_valid(self):
        center, r_out, r_in = ANNULUS
        nv = 7
        held = [i * nv + j for i in range(7) for j in range(7) if i in (0, 6) or j in (0, 6)]
        face, info = dn.trimmed_patch(patch(), [circle2d(center, r_out), circle2d(center, r_in)],
                                      springs=[(2.0, 2.9, (50.0, 72.0, 20.0), 100.0)], fix=held,
                                      report=True)
        self.assertTrue(face.isValid())
        self.assertTrue(info["solver"]["converged"])
        lifted = face.Surface.value(2.0, 2.9).z
        self.assertGreater(lifted, 5.0)
        self.assertEqual(info["trim"]["elements_cut"] + info["trim"]["elements_inside"]
                         + info["trim"]["elements_outside"], 16)


@unittest.skipUnless(S.available(), "solver not built")
class TrimErrorTest(unittest.TestCase):
    def refused(self, loops, expected, **options):
        with self.assertRaises(trim.TrimError) as caught:
            dn.trimmed_patch(patch(), loops, **options)
        self.assertIsInstance(caught.exception, ValueError)
        self.assertIn(expected, str(caught.exception))
        return str(caught.exception)

    def test_loops_that_cross_each_other(self):
        self.refused([circle2d((2, 2), 1.5), circle2d((3.2, 2), 0.5)], "the outer loop and hole 1 cross")
        self.refused([circle2d((2, 2), 1.8), circle2d((1.5, 2), 0.5), circle2d((2.2, 2), 0.5)],
                     "hole 1 and hole 2 cross or touch")

    def test_a_loop_that_crosses_itself(self):
        self.refused([np.array([(0.5, 0.5), (3.5, 3.5), (3.5, 0.5), (0.5, 3.5)])],
                     "the outer loop crosses or touches itself")

    def test_loops_that_leave_the_domain(self):
        message = self.refused([circle2d((2, 2), 2.3)], "the outer loop leaves the parameter domain")
        self.assertIn("[0, 4] x [0, 4] at (4.3, 2)", message)
        self.refused([circle2d((2, 2), 1.9), circle2d((2, 4.2), 0.4)], "hole 1")

    def test_loops_that_are_not_closed(self):
        arc = Part.Geom2d.ArcOfCircle2d(circle2d((2, 2), 1.0), 0.0, 3.0)
        self.refused([arc], "the outer loop is not closed")
        self.refused([segments(TRIANGLE)[:2]], "is not closed")
        gap = segments(TRIANGLE)
        gap[1] = Part.Geom2d.Line2dSegment(V2(3.6, 1.0), V2(1.5, 3.5))
        self.refused([gap], "curve 2 does not start where curve 1 ends")

    def test_holes_outside_or_nested(self):
        self.refused([circle2d((2, 2), 1.0), circle2d((3.5, 3.5), 0.3)], "hole 1 lies outside the outer loop")
        self.refused([circle2d((2, 2), 1.8), circle2d((2, 2), 1.0), circle2d((2, 2), 0.5)],
                     "nested holes are not supported")

    def test_inputs_that_are_not_loops(self):
        self.refused("circle", "loops: expected a non-empty list")
        self.refused([Part.makeCircle(1.0)], "is a 3D curve or shape")
        raised = S.Curve([[0, 0, 1], [1, 0, 1], [1, 1, 1]], [1, 1, 1], [0, 0, 0, 1, 1, 1], 2)
        self.refused([raised], "must lie in the plane z = 0")

    def test_springs_outside_the_trim(self):
        self.refused([circle2d((2, 2), 1.0)], "spring 1 at (u=0.2, v=0.2) lies outside the trimmed patch",
                     springs=[(0.2, 0.2, (0, 0, 10), 1.0)])

    def test_nothing_holds_the_patch(self):
        self.refused([circle2d((2, 2), 1.0)], "nothing holds the patch", force=(0, 0, -1))

    def test_surface_argument(self):
        with self.assertRaises(trim.TrimError) as caught:
            dn.trimmed_patch("surface", [circle2d((2, 2), 1.0)])
        self.assertIn("surface: expected", str(caught.exception))
        with self.assertRaises(trim.TrimError) as caught:
            dn.trimmed_patch(patch())
        self.assertIn("give the trimming loops", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
