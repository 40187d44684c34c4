# SPDX-License-Identifier: GPL-3.0-or-later
"""Lines and conics (as geometry and as edges) through exact NURBS.

Lines and parabolas keep their parameter, so the reference evaluation must
equal the curve's own value() at the same parameter. Circles, ellipses and
hyperbolas get the rational tan(t/2) parameter, so each reference point must
lie on the analytic curve, at a conic parameter that increases with the NURBS
parameter and matches it at the knots (the span ends)."""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from .checks import TOL, V, conic_parameter, curve_sample_deviation, size_of, unwrap_near, xyz
from .support import convert
from . import reference_nurbs as ref


def _conic_edges():
    circle = Part.Circle(V(1, 2, 3), V(0.3, -0.2, 1), 2.5)
    ellipse = Part.Ellipse(V(-1, 0, 2), 4.0, 1.5)
    ellipse.Axis = V(1, 1, 1)
    hyperbola = Part.Hyperbola(V(0, 0, 0), 2.0, 1.0)
    hyperbola.Center = V(0.5, 0.5, -1)
    return [
        ("full circle", circle, None, True),
        ("circle arc", circle, (0.3, 2.0), False),
        ("closed circle not starting at 0", circle, (1.0, 1.0 + 2 * math.pi), False),
        ("long circle arc", circle, (-2.0, 3.5), False),
        ("full ellipse", ellipse, None, True),
        ("ellipse arc", ellipse, (0.2, 4.4), False),
        ("hyperbola arc", hyperbola, (-1.5, 2.0), False),
    ]


class TestLinesAndParabolas(unittest.TestCase):

    def _check_same_parameter(self, obj, curve, param_range=None):
        arrays = convert.curve_arrays(obj, param_range=param_range)
        params = ref.sample_parameters(arrays["knots"], arrays["degree"], arrays["periodic"])
        self.assertLess(curve_sample_deviation(arrays, curve.value, params),
                        TOL * size_of(arrays["poles"]))
        return arrays

    def test_line_segment(self):
        segment = Part.LineSegment(V(1, 2, 3), V(-4, 0.5, 7))
        arrays = self._check_same_parameter(segment, segment)
        self.assertEqual(arrays["degree"], 1)
        self.assertEqual(ref.domain(arrays["knots"], 1, False),
                         (segment.FirstParameter, segment.LastParameter))

    def test_line_segment_edge(self):
        edge = Part.makeLine(V(0, 0, 0), V(3, 4, 0))
        self._check_same_parameter(edge, edge.Curve)

    def test_infinite_line_with_range(self):
        line = Part.Line(V(1, 0, 0), V(3, 1, 0))
        arrays = self._check_same_parameter(line, line, param_range=(-2.0, 5.0))
        self.assertEqual(ref.domain(arrays["knots"], 1, False), (-2.0, 5.0))

    def test_infinite_line_without_range_is_refused(self):
        with self.assertRaisesRegex(ValueError, "unbounded"):
            convert.curve_arrays(Part.Line(V(0, 0, 0), V(1, 0, 0)))

    def test_parabola_edge(self):
        parabola = Part.Parabola()
        parabola.Focal = 0.7
        parabola.Center = V(1, -1, 0.5)
        edge = Part.Edge(parabola, -1.3, 2.1)
        arrays = self._check_same_parameter(edge, edge.Curve)
        self.assertEqual(arrays["degree"], 2)


class TestConics(unittest.TestCase):

    def test_points_lie_on_the_conic_in_order(self):
        for name, conic, rng, periodic in _conic_edges():
            with self.subTest(name):
                edge = Part.Edge(conic, *rng) if rng else Part.Edge(conic)
                first, last = edge.ParameterRange
                arrays = convert.curve_arrays(edge)
                self.assertEqual(arrays["periodic"], periodic)
                self.assertEqual(arrays["degree"], 2)
                size = size_of(arrays["poles"])
                knots = arrays["knots"]
                self.assertEqual(ref.domain(knots, 2, periodic), (first, last))
                previous = -math.inf
                for s in np.linspace(first, last, 101):
                    point = ref.curve_point(arrays, s)
                    t = conic_parameter(edge.Curve, point)
                    if not isinstance(conic, Part.Hyperbola):
                        t = unwrap_near(t, s)
                    self.assertLess(np.linalg.norm(xyz(edge.Curve.value(t)) - point), TOL * size)
                    self.assertGreater(t, previous - 1e-12)
                    previous = t
                for k in sorted(set(knots)):  # span ends sit on their own parameter
                    t = conic_parameter(edge.Curve, ref.curve_point(arrays, k))
                    if not isinstance(conic, Part.Hyperbola):
                        t = unwrap_near(t, k)
                    self.assertAlmostEqual(t, k, delta=1e-12 * max(1.0, abs(k)))

    def test_periodic_seam(self):
        circle = Part.Circle(V(0, 0, 0), V(0, 0, 1), 3.0)
        arrays = convert.curve_arrays(circle)
        for s in (-1e-13, 1e-13, 2 * math.pi - 1e-13, 2 * math.pi + 1e-13, 2 * math.pi + 1.0):
            point = ref.curve_point(arrays, s)
            self.assertAlmostEqual(float(np.linalg.norm(point)), 3.0, delta=TOL * 3)
        np.testing.assert_allclose(ref.curve_point(arrays, 2 * math.pi + 1.0),
                                   ref.curve_point(arrays, 1.0), atol=TOL * 3, rtol=0)

    def test_end_points_are_the_edge_vertices(self):
        for name, conic, rng, _ in _conic_edges():
            with self.subTest(name):
                edge = Part.Edge(conic, *rng) if rng else Part.Edge(conic)
                arrays = convert.curve_arrays(edge)
                first, last = edge.ParameterRange
                size = size_of(arrays["poles"])
                self.assertLess(np.linalg.norm(ref.curve_point(arrays, first)
                                               - xyz(edge.Vertexes[0].Point)), TOL * size)
                self.assertLess(np.linalg.norm(ref.curve_point(arrays, last)
                                               - xyz(edge.Vertexes[-1].Point)), TOL * size)

    def test_geometry_objects(self):
        # Circle / ArcOfCircle / ArcOfEllipse geometry, not edges.
        circle = Part.Circle(V(1, 1, 0), V(0, 0, 1), 2.0)
        for geom, periodic in ((circle, True), (Part.ArcOfCircle(circle, 0.5, 2.5), False),
                               (Part.ArcOfEllipse(Part.Ellipse(V(0, 0, 0), 3, 1), -1.0, 1.0), False)):
            with self.subTest(type(geom).__name__):
                arrays = convert.curve_arrays(geom)
                self.assertEqual(arrays["periodic"], periodic)
                self.assertEqual(ref.domain(arrays["knots"], 2, periodic),
                                 (geom.FirstParameter, geom.LastParameter))
                start = xyz(geom.value(geom.FirstParameter))
                self.assertLess(np.linalg.norm(ref.curve_point(arrays, geom.FirstParameter) - start),
                                TOL * size_of(arrays["poles"]))

    def test_range_beyond_one_turn_keeps_its_parameters(self):
        # BRepBuilderAPI_MakeEdge folds such ranges into [0, 2 pi); the arrays
        # must still be labelled by the requested parameters.
        circle = Part.Circle(V(1, 0, 0), V(0, 0, 1), 2.0)
        for first, last in ((10.0, 12.0), (-7.0, -5.5), (2 * math.pi - 1e-14, 2.5 * math.pi)):
            with self.subTest((first, last)):
                arrays = convert.curve_arrays(circle, param_range=(first, last))
                self.assertEqual(ref.domain(arrays["knots"], 2, False), (first, last))
                for s in list(np.linspace(first, last, 21)) + sorted(set(arrays["knots"])):
                    point = ref.curve_point(arrays, s)
                    t = unwrap_near(conic_parameter(circle, point), s)
                    self.assertLess(np.linalg.norm(xyz(circle.value(t)) - point), TOL * 3)
                    if s in arrays["knots"]:
                        self.assertAlmostEqual(t, s, delta=1e-12 * max(1.0, abs(s)))

    def test_placed_circle_edge(self):
        edge = Part.makeCircle(2.0, V(0, 0, 0), V(0, 0, 1))
        edge.Placement = FreeCAD.Placement(V(5, 1, -2), FreeCAD.Rotation(V(1, 0, 0), 30))
        arrays = convert.curve_arrays(edge)
        center, axis = xyz(edge.Curve.Center), xyz(edge.Curve.Axis)
        for s in np.linspace(0, 2 * math.pi, 37):
            d = ref.curve_point(arrays, s) - center
            self.assertAlmostEqual(float(np.linalg.norm(d)), 2.0, delta=TOL * 7)
            self.assertAlmostEqual(float(d @ axis), 0.0, delta=TOL * 7)

    def test_conic_round_trip(self):
        for name, conic, rng, periodic in _conic_edges():
            with self.subTest(name):
                edge = Part.Edge(conic, *rng) if rng else Part.Edge(conic)
                arrays = convert.curve_arrays(edge)
                again = convert.curve_arrays(convert.make_bspline_curve(**arrays))
                for key in ("poles", "weights", "knots"):
                    np.testing.assert_array_equal(again[key], arrays[key])
                self.assertEqual(again["periodic"], periodic)


if __name__ == "__main__":
    unittest.main()
