# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/morph.py inputs: compatibility of different curves, parallel planes, several
shapes, orientation, offsets, the rotation override, minimal energy, and the errors."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry import _morph_errors as errors
from DNurbsWorkbench.geometry._morph_loop import profile_loop
from DNurbsWorkbench.geometry.morph import morph
from tests.geometry.test_morph import ELLIPSE_AREA, HELICAL, ellipses, green_area, polygon

V = FreeCAD.Vector
SQUARE = [(0, 0), (2, 0), (2, 2), (0, 2)]
RULE = np.polynomial.legendre.leggauss(8)  # exact for the polynomial parts, fine for the rest


def gap_to(shape, edge, samples=80):
    return max(shape.distToShape(Part.Vertex(p))[0] for p in edge.discretize(samples))


def hexagon(z):
    return polygon([(1 + 1.5 * math.cos(a), 1 + 1.5 * math.sin(a))
                    for a in np.linspace(0, 2 * math.pi, 7)[:-1]], z)


class TestCompatibility(unittest.TestCase):

    def test_square_and_hexagon_in_parallel_planes(self):
        square, hexa = polygon(SQUARE), hexagon(5.0)
        m = morph(square, hexa)
        self.assertEqual(m.report["compatibility"], "exact")
        self.assertEqual(m.report["deviations"], [0.0, 0.0])
        self.assertEqual(m.report["poles_v"], 8)       # knots 0, 1/6, 1/4, 1/3, ... united
        self.assertFalse(m.coplanar)
        self.assertLess(gap_to(square, m.section(0.0)), 1e-9)
        self.assertLess(gap_to(hexa, m.section(1.0)), 1e-9)
        for t in (0.2, 0.5, 0.9):                      # each section in its own plane z = 5 t
            box = m.section(t).BoundBox
            self.assertAlmostEqual(box.ZMin, 5.0 * t, places=12)
            self.assertAlmostEqual(box.ZMax, 5.0 * t, places=12)

    def test_ellipse_and_square_are_re_approximated_with_the_deviation_reported(self):
        circle = Part.makeCircle(1.0, V(1, 1, 0))
        m = morph(polygon(SQUARE), circle, tolerance=1e-4)
        self.assertEqual(m.report["compatibility"], "approximated")
        square_dev, circle_dev = m.report["deviations"]
        self.assertEqual(square_dev, 0.0)
        self.assertGreater(circle_dev, 0.0)
        self.assertLessEqual(circle_dev, 1e-4)
        radii = [math.hypot(p.x - 1, p.y - 1) for p in m.section(1.0).discretize(500)]
        # distance to the circle <= distance at the same parameter, sampled between samples
        self.assertLess(max(abs(r - 1.0) for r in radii), 1.01 * circle_dev)
        self.assertLess(gap_to(polygon(SQUARE), m.section(0.0)), 1e-9)

    def test_a_cubic_bspline_and_a_polygon_are_made_compatible_exactly(self):
        curve = Part.BSplineCurve()
        curve.buildFromPoles([V(3 * math.cos(a), 2 * math.sin(a), 0)
                              for a in np.linspace(0, 2 * math.pi, 9)[:-1]], True, 3)
        m = morph(curve.toShape(), polygon([(-1, -1), (1, -1), (1, 1), (-1, 1), (-2, 0)]))
        self.assertEqual(m.report["compatibility"], "exact")
        self.assertEqual(m.report["degree_v"], 3)
        self.assertLess(gap_to(curve.toShape(), m.section(0.0)), 1e-9)

    def test_wire_of_lines_and_arcs(self):
        base = Part.makeBox(4, 2, 1)
        upright = [e for e in base.Edges if abs(e.BoundBox.ZLength - 1) < 1e-9]
        rounded = base.makeFillet(0.5, upright)
        profile = min(rounded.Faces, key=lambda f: f.CenterOfMass.z).OuterWire
        a, _ = ellipses()
        m = morph(profile, a, tolerance=1e-3)
        self.assertEqual(m.report["compatibility"], "approximated")  # arcs and ellipse
        deviation = m.report["deviations"][0]
        self.assertLess(deviation, 1e-3)
        self.assertLess(gap_to(profile, m.section(0.0), 400), 1.01 * deviation)

    def test_length_parametrization(self):
        rectangle = polygon([(0, 0), (4, 0), (4, 1), (0, 1)])
        self.assertEqual(list(profile_loop(rectangle, "r", "edges").knots), [0, .25, .5, .75, 1])
        self.assertEqual(list(profile_loop(rectangle, "r", "length").knots), [0, .4, .5, .9, 1])


class TestCorrespondence(unittest.TestCase):

    def test_a_shape_running_the_other_way_is_reversed(self):
        # Clockwise from (0, 2), reversed: (0, 2), (0, 0), (2, 0), (2, 2) against a's
        # (0, 0), (2, 0), (2, 2), (0, 2); the average is the diamond of the edge midpoints
        # (unreversed it would collapse onto two segments).
        m = morph(polygon(SQUARE), polygon(SQUARE[::-1]))
        self.assertEqual(m.report["reversed"], [False, True])
        corners = [tuple(round(c, 12) for c in p)[:2] for p in m.section_curve(0.5).getPoles()]
        self.assertEqual(corners, [(0, 1), (1, 0), (2, 1), (1, 2)])
        self.assertAlmostEqual(green_area(m.section(0.5)), 2.0, places=12)

    def test_offset_shifts_the_correspondence(self):
        m = morph(polygon(SQUARE), polygon(SQUARE), offset=0.25)
        poles = [tuple(round(c, 12) for c in p)[:2] for p in m.section_curve(0.5).getPoles()]
        self.assertEqual(poles, [(1, 0), (2, 1), (1, 2), (0, 1)])  # the edge midpoints

    def test_rotation_zero_overrides_the_estimate(self):
        a, b = ellipses()
        m = morph(a, b, rotation=0.0, **HELICAL)
        self.assertEqual(m.report["estimated_angles"], [90.0])
        self.assertAlmostEqual(abs(green_area(m.section(0.5))) / ELLIPSE_AREA, 0.5, places=9)


class TestSeveralShapes(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.shapes = []
        for angle in (0, 60, 120):
            e, _ = ellipses()
            e.rotate(V(0, 0, 0), V(0, 0, 1), angle)
            cls.shapes.append(e)

    def test_free_blend_passes_through_the_middle_shape(self):
        m = morph(*self.shapes, tension=(0.0, 0.0), rigidity=(1000.0, 0.0, 0.0))
        self.assertEqual(m.report["rows"], 5)
        self.assertEqual(list(m.times), [0.0, 0.5, 1.0])
        self.assertLess(gap_to(self.shapes[1], m.section(0.5)), 1e-9)
        self.assertLess(gap_to(self.shapes[2], m.section(1.0)), 1e-9)

    def test_free_blend_is_an_energy_minimum(self):
        # beta11 only: E = integral of |S_uu|^2 over the domain, by Gauss quadrature of the
        # Part surface's own second derivative; moving row 1 by +d and row 3 by -d keeps every
        # constraint (N1(1/2) = N3(1/2) for uniform knots) and must not lower it.
        m = morph(*self.shapes, tension=(0.0, 0.0), rigidity=(1000.0, 0.0, 0.0))

        def energy(surface):
            total = 0.0
            ku, kv = surface.getUKnots(), surface.getVKnots()
            for u0, u1 in zip(ku, ku[1:]):
                for v0, v1 in zip(kv, kv[1:]):
                    for x, wx in zip(*RULE):
                        for y, wy in zip(*RULE):
                            u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * x
                            v = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * y
                            d = surface.getDN(u, v, 2, 0)
                            total += 0.25 * (u1 - u0) * (v1 - v0) * wx * wy * d.dot(d)
            return total

        def moved(step):
            s = m.surface.copy()
            for j in range(1, s.NbVPoles + 1):
                s.setPole(2, j, s.getPole(2, j) + step, s.getWeight(2, j))
                s.setPole(4, j, s.getPole(4, j) - step, s.getWeight(4, j))
            return s

        e0 = energy(m.surface)
        for step in (V(0.01, 0, 0), V(0, -0.02, 0)):
            plus, minus = energy(moved(step)), energy(moved(-step))
            self.assertGreater(plus, e0)
            self.assertGreater(minus, e0)
            self.assertLess(abs(plus - minus), 1e-6 * (plus - e0))

    def test_helical_blend_through_three_shapes(self):
        m = morph(*self.shapes, **HELICAL)
        self.assertEqual([round(a, 9) for a in m.angles], [60.0, 60.0])
        self.assertLess(gap_to(self.shapes[1], m.section(0.5)), 1e-9)
        for t in (0.2, 0.7):
            self.assertAlmostEqual(abs(green_area(m.section(t))) / ELLIPSE_AREA, 1.0, places=9)


class TestErrors(unittest.TestCase):

    def raises(self, kind, text, *shapes, **options):
        with self.assertRaises(kind) as caught:
            morph(*shapes, **options)
        self.assertIn(text, str(caught.exception))
        self.assertIsInstance(caught.exception, ValueError)

    def test_not_closed(self):
        open_wire = Part.makePolygon([V(0, 0, 0), V(1, 0, 0), V(1, 1, 0)])
        self.raises(errors.NotClosedError, "shape_b is not closed", polygon(SQUARE), open_wire)
        self.raises(errors.NotClosedError, "shape_a is not closed (its ends are 1 mm apart)",
                    Part.makeLine(V(0, 0, 0), V(1, 0, 0)), polygon(SQUARE))

    def test_not_planar(self):
        bent = Part.makePolygon([V(0, 0, 0), V(2, 0, 0), V(2, 2, 0.5), V(0, 2, 0), V(0, 0, 0)])
        self.raises(errors.NotPlanarError, "shape_b is not planar", polygon(SQUARE), bent)
        flat = Part.makePolygon([V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(0, 0, 0)])
        self.raises(errors.NotPlanarError, "degenerate", flat, polygon(SQUARE))

    def test_planes_not_parallel(self):
        tilted = Part.makeCircle(1.0, V(0, 0, 3), V(1, 0, 1))
        self.raises(errors.PlanesNotParallelError, "not parallel (they meet at 45 degrees)",
                    polygon(SQUARE), tilted)

    def test_planes_out_of_order(self):
        self.raises(errors.MorphError, "distinct parallel planes", polygon(SQUARE),
                    hexagon(5.0), hexagon(2.0))

    def test_bad_options(self):
        a, b = ellipses()
        self.raises(errors.MorphError, "tension alpha11 or rigidity beta11", a, b, tension=(0, 0))
        self.raises(errors.MorphError, "rigidity (beta11, beta12, beta22) must be 3", a, b,
                    rigidity=(1, 2))
        self.raises(errors.MorphError, "too large for one helical segment", a, b,
                    rotation=175.0, **HELICAL)
        self.raises(errors.MorphError, "times must be 2 increasing", a, b, times=(0.0, 0.5))
        self.raises(errors.MorphError, "rows must be at least 3", a, b, rows=2)
        self.raises(errors.MorphError, "rotation_constraint must be one of", a, b,
                    rotation_constraint="spiral", **HELICAL)
        self.raises(errors.MorphError, "parametrization must be one of", a, b,
                    parametrization="angle")
        with self.assertRaises(errors.MorphError):
            morph(a, b).section(1.5)

    def test_shape_with_two_wires(self):
        two = Part.Compound([polygon(SQUARE), hexagon(0.0)])
        self.raises(errors.MorphError, "must hold one closed profile", two, polygon(SQUARE))


if __name__ == "__main__":
    unittest.main()
