# SPDX-License-Identifier: GPL-3.0-or-later
"""2D curves (trimming curves in a (u, v) plane) through exact NURBS."""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from .checks import TOL, ring_poles, size_of, unwrap_near, wavy_weights
from .support import convert
from . import reference_nurbs as ref

G2 = Part.Geom2d
V2 = FreeCAD.Base.Vector2d


def xy(point):
    return np.array([point.x, point.y])


def deviation(arrays, value, params):
    return max(np.linalg.norm(ref.curve_point(arrays, u) - xy(value(u))) for u in params)


def conic2d_parameter(conic, point):
    """Parameter of a point on a Circle2d / Ellipse2d / Hyperbola2d from the
    conic's frame attributes (Location, XAxis, YAxis, radii)."""
    d = point - xy(conic.Location)
    if isinstance(conic, G2.Circle2d):
        a = b = conic.Radius
    else:
        a, b = conic.MajorRadius, conic.MinorRadius
    x, y = d @ xy(conic.XAxis) / a, d @ xy(conic.YAxis) / b
    return math.asinh(y) if isinstance(conic, G2.Hyperbola2d) else math.atan2(y, x)


def _conics():
    circle = G2.Circle2d(V2(1.0, -2.0), 1.5)
    clockwise = G2.Circle2d(V2(0.5, 0.5), 0.25)
    clockwise.reverse()  # indirect frame, as on hole pcurves
    ellipse = G2.Ellipse2d(V2(2, 1), 3.0, 1.2)
    ellipse.rotate(V2(2, 1), 0.6)
    hyperbola = G2.Hyperbola2d(V2(-1, 0), 2.0, 0.5)
    return [
        ("full circle", circle, circle, None, True),
        ("clockwise circle", clockwise, clockwise, None, True),
        ("arc of circle", G2.ArcOfCircle2d(circle, 0.4, 2.9), circle, None, False),
        ("full ellipse", ellipse, ellipse, None, True),
        ("arc of ellipse", G2.ArcOfEllipse2d(ellipse, -1.0, 3.5), ellipse, None, False),
        ("hyperbola piece", hyperbola, hyperbola, (-1.2, 1.7), False),
        ("arc of hyperbola", G2.ArcOfHyperbola2d(hyperbola, 0.1, 0.9), hyperbola, None, False),
    ]


class TestConics2d(unittest.TestCase):

    def test_points_lie_on_the_conic_in_order(self):
        for name, geom, basis, rng, periodic in _conics():
            with self.subTest(name):
                arrays = convert.curve2d_arrays(geom, rng)
                self.assertEqual(arrays["poles"].shape[1], 2)
                self.assertEqual(arrays["periodic"], periodic)
                first, last = rng or (geom.FirstParameter, geom.LastParameter)
                self.assertEqual(ref.domain(arrays["knots"], 2, periodic), (first, last))
                size = size_of(arrays["poles"])
                hyperbolic = isinstance(basis, G2.Hyperbola2d)
                previous = -math.inf
                for s in ref.sample_parameters(arrays["knots"], 2, periodic, count=61, beyond=False):
                    point = ref.curve_point(arrays, s)
                    t = conic2d_parameter(basis, point)
                    t = t if hyperbolic else unwrap_near(t, s)
                    self.assertLess(np.linalg.norm(xy(basis.value(t)) - point), TOL * size)
                for s in np.linspace(first, last, 41):
                    t = conic2d_parameter(basis, ref.curve_point(arrays, s))
                    t = t if hyperbolic else unwrap_near(t, s)
                    self.assertGreater(t, previous - 1e-12)
                    previous = t
                for k in sorted(set(arrays["knots"])):
                    t = conic2d_parameter(basis, ref.curve_point(arrays, k))
                    t = t if hyperbolic else unwrap_near(t, k)
                    self.assertAlmostEqual(t, k, delta=1e-12 * max(1.0, abs(k)))

    def test_same_layout_as_opencascade_space_conics(self):
        # A 2D circle arc and the same arc in 3D (OpenCASCADE's conversion)
        # share knots and weights.
        for first, last in ((0.3, 2.0), (0.0, 4.0), (1.0, 1.0 + 2 * math.pi), (-3.0, 2.9)):
            with self.subTest((first, last)):
                flat = convert.curve2d_arrays(G2.ArcOfCircle2d(G2.Circle2d(V2(0, 0), 2.0), first, last))
                space = convert.curve_arrays(Part.Edge(Part.Circle(), first, last))
                np.testing.assert_allclose(flat["knots"], space["knots"], rtol=0, atol=1e-15)
                np.testing.assert_allclose(flat["weights"], space["weights"], rtol=0, atol=1e-15)

    def test_periodic_circle_seam(self):
        circle = G2.Circle2d(V2(1.0, -2.0), 1.5)
        arrays = convert.curve2d_arrays(circle)
        for s in (2 * math.pi + 0.3, -0.3, 2 * math.pi + 1e-13):
            t = unwrap_near(conic2d_parameter(circle, ref.curve_point(arrays, s)), s)
            self.assertLess(np.linalg.norm(xy(circle.value(t)) - ref.curve_point(arrays, s)), TOL * 3)


class TestOther2d(unittest.TestCase):

    def test_line_segment_keeps_parameter(self):
        segment = G2.Line2dSegment(V2(0, 1), V2(2, 5))
        arrays = convert.curve2d_arrays(segment)
        params = ref.sample_parameters(arrays["knots"], 1, False)
        self.assertLess(deviation(arrays, segment.value, params), TOL * 5)

    def test_line_needs_a_range(self):
        line = G2.Line2d(V2(0, 0), V2(1, 1))
        with self.assertRaisesRegex(ValueError, "unbounded"):
            convert.curve2d_arrays(line)
        arrays = convert.curve2d_arrays(line, (-1.0, 3.0))
        params = ref.sample_parameters(arrays["knots"], 1, False)
        self.assertLess(deviation(arrays, line.value, params), TOL * 3)

    def test_parabola_keeps_parameter(self):
        parabola = G2.Parabola2d()
        parabola.Focal = 0.8
        parabola.Location = V2(1, 1)
        parabola.rotate(V2(0, 0), 0.3)
        arrays = convert.curve2d_arrays(parabola, (-2.0, 1.5))
        params = ref.sample_parameters(arrays["knots"], 2, False)
        self.assertLess(deviation(arrays, parabola.value, params), TOL * size_of(arrays["poles"]))

    def test_bspline2d_copies_and_round_trips(self):
        for periodic, distinct, mults in ((False, [0, 1, 2.5, 4], [4, 1, 2, 4]),
                                          (True, [0, 0.5, 2, 3, 3.5], [2, 1, 3, 1, 2])):
            with self.subTest(periodic=periodic):
                n = sum(mults[:-1]) if periodic else sum(mults) - 4
                poles, weights = ring_poles(n)[:, :2], wavy_weights(n)
                curve = G2.BSplineCurve2d()
                curve.buildFromPolesMultsKnots([V2(*p) for p in poles], mults, distinct,
                                               periodic, 3, list(weights))
                arrays = convert.curve2d_arrays(curve)
                np.testing.assert_array_equal(arrays["poles"], poles)
                params = ref.sample_parameters(arrays["knots"], 3, periodic)
                self.assertLess(deviation(arrays, curve.value, params), TOL * size_of(poles))
                rebuilt = convert.make_bspline_curve2d(**arrays)
                self.assertEqual(rebuilt.getKnots(), curve.getKnots())
                self.assertEqual(rebuilt.getMultiplicities(), curve.getMultiplicities())
                self.assertEqual(rebuilt.isPeriodic(), periodic)
                self.assertEqual(rebuilt.getWeights(), curve.getWeights())

    def test_periodic_bspline2d_as_a_trimming_curve(self):
        # A piece across the seam and the full period, both clamped.
        poles = ring_poles(6)[:, :2]
        curve = G2.BSplineCurve2d()
        curve.buildFromPolesMultsKnots([V2(*p) for p in poles], [1] * 7, list(range(7)), True, 3)
        for rng in ((4.5, 7.5), (0.0, 6.0)):
            with self.subTest(rng):
                arrays = convert.curve2d_arrays(curve, rng, periodic_ok=False)
                self.assertFalse(arrays["periodic"])
                self.assertEqual(ref.domain(arrays["knots"], 3, False), rng)
                params = ref.sample_parameters(arrays["knots"], 3, False)
                self.assertLess(deviation(arrays, curve.value, params), TOL * size_of(poles))

    def test_bezier2d(self):
        bezier = G2.BezierCurve2d()
        bezier.setPoles([V2(0, 0), V2(1, 2), V2(3, -1)])
        bezier.setWeight(2, 0.4)
        arrays = convert.curve2d_arrays(bezier)
        params = ref.sample_parameters(arrays["knots"], 2, False)
        self.assertLess(deviation(arrays, bezier.value, params), TOL * 3)

    def test_offset_curve_is_refused_by_name(self):
        offset = G2.OffsetCurve2d(G2.Circle2d(V2(0, 0), 1.0), 0.5)
        with self.assertRaisesRegex(ValueError, "OffsetCurve2d"):
            convert.curve2d_arrays(offset)


if __name__ == "__main__":
    unittest.main()
