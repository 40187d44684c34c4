# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry.generators: D-NURBS generator curves made from edges, exactly.

References are OpenCASCADE's own evaluation of the input edges (the generator
must trace the same point set), FreeCAD's edge lengths and closedness, and the
constraint definitions evaluated directly on the relaxed curves.
"""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from DNurbsWorkbench.geometry._cross_section_errors import GeneratorError
from DNurbsWorkbench.geometry.generators import Generator
from DNurbsWorkbench import solver

V = FreeCAD.Vector
TOL = 1e-12


def distance_to_edges(point, edges):
    """Distance from ``point`` to the nearest of ``edges`` (projection on each curve)."""
    best = math.inf
    for e in edges:
        t = min(max(e.Curve.parameter(V(*point)), e.FirstParameter), e.LastParameter)
        best = min(best, (e.Curve.value(t) - V(*point)).Length)
    return best


def assert_traces(test, curve, edges, tol=1e-9, samples=400):
    """``curve`` runs over the edges once: its points lie on them and its length is theirs."""
    params = np.linspace(0, 1, samples + 1)
    points = np.array([curve.evaluate(u) for u in params])
    test.assertLess(max(distance_to_edges(x, edges) for x in points), tol)
    knots = np.asarray(curve.knots)
    fine_params = np.unique(np.concatenate([np.linspace(0, 1, 20001), knots[(knots >= 0) & (knots <= 1)]]))
    fine = np.array([curve.evaluate(u) for u in fine_params])  # corners sit at knots
    length = np.sum(np.linalg.norm(np.diff(fine, axis=0), axis=1))
    test.assertAlmostEqual(length, sum(e.Length for e in edges), delta=1e-5 * length)


class TestFromEdges(unittest.TestCase):

    def test_circle_becomes_a_periodic_exact_circle(self):
        edge = Part.makeCircle(2.5, V(1, 2, 3), V(0, 1, 1))
        g = Generator(edge, "profile")
        self.assertTrue(g.closed)
        self.assertEqual(g.curve.domain(0), (0.0, 1.0))
        centre, normal = np.array([1, 2, 3.0]), np.array([0, 1, 1.0]) / math.sqrt(2)
        for u in np.linspace(0, 1, 101):
            d = g.curve.evaluate(u) - centre
            self.assertAlmostEqual(np.linalg.norm(d), 2.5, delta=TOL * 10)
            self.assertAlmostEqual(d @ normal, 0.0, delta=TOL * 10)

    def test_open_bspline_keeps_its_poles_and_maps_its_domain_to_unit(self):
        poles = [V(0, 0, 0), V(1, 2, 0), V(3, 2, 1), V(4, 0, 0), V(6, 1, 0)]
        c = Part.BSplineCurve()
        c.buildFromPolesMultsKnots(poles, [4, 1, 4], [2.0, 3.0, 7.0], False, 3)
        g = Generator(c, "trajectory")
        self.assertFalse(g.closed)
        np.testing.assert_array_equal(g.curve.poles, np.array([tuple(p) for p in poles]))
        for s in np.linspace(0, 1, 21):
            self.assertLess(np.linalg.norm(g.curve.evaluate(s) - np.array(c.value(2 + 5 * s))), 1e-13)

    def test_chain_of_line_arc_line_is_joined_exactly(self):
        # an open chain given out of order and with one edge reversed
        a = Part.makeLine(V(0, 0, 0), V(10, 0, 0))
        arc = Part.Edge(Part.ArcOfCircle(V(10, 0, 0), V(12, 2, 0), V(10, 4, 0)))
        b = Part.makeLine(V(0, 4, 0), V(10, 4, 0))  # runs against the chain
        g = Generator([arc, b, a], "trajectory")
        self.assertFalse(g.closed)
        self.assertEqual(g.curve.degree, 2)
        assert_traces(self, g.curve, [a, arc, b])
        ends = {tuple(np.round(g.curve.evaluate(u), 12)) for u in (0.0, 1.0)}
        self.assertEqual(ends, {(0.0, 0.0, 0.0), (0.0, 4.0, 0.0)})

    def test_closed_wire_becomes_periodic(self):
        wire = Part.makePolygon([V(0, 0, 0), V(4, 0, 0), V(4, 3, 0), V(0, 3, 0), V(0, 0, 0)])
        g = Generator(wire, "profile")
        self.assertTrue(g.closed)
        self.assertTrue(g.curve.periodic)
        assert_traces(self, g.curve, wire.Edges)  # one period is the whole perimeter

    def test_closed_clamped_bspline_becomes_periodic_with_the_same_points(self):
        poles = [V(0, 0, 0), V(2, -1, 0), V(3, 2, 0), V(0, 3, 0), V(-1, 1, 0), V(0, 0, 0)]
        c = Part.BSplineCurve()
        c.buildFromPolesMultsKnots(poles, [4, 1, 1, 4], [0, 1, 2, 3], False, 3)
        g = Generator(c.toShape(), "profile")
        self.assertTrue(g.closed)
        for s in np.linspace(0, 1, 31):
            self.assertLess(np.linalg.norm(g.curve.evaluate(s) - np.array(c.value(3 * s))), 1e-12)

    def test_closed_but_kept_open_on_request(self):
        g = Generator(Part.makePolygon([V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(0, 0, 0)]), "profile",
                      closed=False)
        self.assertFalse(g.closed)

    def test_solver_curve_is_taken_as_it_is(self):
        c = solver.Curve.from_part(Part.makeCircle(1.0))
        g = Generator(c, "profile")
        np.testing.assert_array_equal(g.curve.p, c.p)


class TestBadGenerators(unittest.TestCase):

    def assert_refused(self, fragment, *args, **kwargs):
        with self.assertRaises(GeneratorError) as ctx:
            Generator(*args, **kwargs)
        self.assertIn(fragment, str(ctx.exception))
        self.assertIsInstance(ctx.exception, ValueError)

    def test_zero_length_curve(self):
        c = Part.BSplineCurve()
        c.buildFromPolesMultsKnots([V(1, 1, 1)] * 4, [4, 4], [0, 1], False, 3)
        self.assert_refused("zero length", c.toShape(), "profile")

    def test_zero_length_edge_in_a_chain(self):
        dot = Part.BSplineCurve()
        dot.buildFromPolesMultsKnots([V(5, 0, 0)] * 2, [2, 2], [0, 1], False, 1)
        edges = [Part.makeLine(V(0, 0, 0), V(5, 0, 0)), dot.toShape(), Part.makeLine(V(5, 0, 0), V(5, 5, 0))]
        self.assert_refused("(edge 2) has zero length", edges, "trajectory")

    def test_disconnected_edges(self):
        edges = [Part.makeLine(V(0, 0, 0), V(1, 0, 0)), Part.makeLine(V(2, 0, 0), V(3, 0, 0))]
        self.assert_refused("do not form one connected chain", edges, "trajectory")

    def test_open_curve_where_a_closed_one_is_needed(self):
        self.assert_refused("is open (its ends are 10 mm apart)",
                            Part.makeLine(V(0, 0, 0), V(10, 0, 0)), "trajectory", closed=True)

    def test_not_a_curve(self):
        self.assert_refused("expected a Part.Edge", 42, "profile")
        self.assert_refused("has no edges", Part.Shape(), "profile")


class TestSpringsAndConstraints(unittest.TestCase):

    def setUp(self):
        self.g = Generator(Part.makeCircle(2.0), "profile")

    def test_parameters_outside_an_open_curve_are_refused(self):
        g = Generator(Part.makeLine(V(0, 0, 0), V(1, 0, 0)), "trajectory")
        with self.assertRaises(GeneratorError) as ctx:
            g.add_spring(1.5, (0, 0, 0), 1.0)
        self.assertIn("u = 1.5 lies outside", str(ctx.exception))

    def test_periodic_parameters_wrap(self):
        self.g.hold_point(1.25)
        self.assertAlmostEqual(self.g.points[0][0], 0.25)

    def test_bad_values(self):
        with self.assertRaises(GeneratorError):
            self.g.add_spring(0.2, (0, 0, 0), 0.0)
        with self.assertRaises(GeneratorError):
            self.g.fix([99])
        with self.assertRaises(GeneratorError):
            self.g.fix_ends()  # closed: no ends
        with self.assertRaises(GeneratorError):
            self.g.keep_coordinate("w")

    def test_constraints_reduce_as_declared(self):
        c = solver.Constraints([self.g.curve])
        self.g.fix([0]).hold_point(0.5).hold_tangent(0.25)
        self.g.add_constraints(c, 0)
        c.fix_weights()
        G, q0 = c.reduce(weights="frozen")
        # 6 control points x 3 coordinates, minus 3 (fixed) 3 (point) 2 (tangent direction)
        self.assertEqual(G.shape[1], 18 - 3 - 3 - 2)
        # every admissible state keeps the tangent at u = 0.25 parallel to the drawn one
        d0 = self.g.curve.derivatives(0.25, order=1)[1]
        rng = np.random.RandomState(1)
        for _ in range(3):
            probe = self.g.curve.copy()
            probe.p = G @ rng.normal(size=G.shape[1]) + q0
            d = probe.derivatives(0.25, order=1)[1]
            self.assertLess(np.linalg.norm(np.cross(d, d0)), 1e-9 * np.linalg.norm(d) * np.linalg.norm(d0))
            np.testing.assert_allclose(probe.evaluate(0.5), self.g.curve.evaluate(0.5), atol=1e-9)

    def test_tangent_constraints_need_frozen_weights(self):
        self.g.hold_tangent(0.1)
        with self.assertRaises(GeneratorError):
            self.g.add_constraints(solver.Constraints([self.g.curve]), 0, weights="dynamic")


if __name__ == "__main__":
    unittest.main()
