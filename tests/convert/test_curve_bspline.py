# SPDX-License-Identifier: GPL-3.0-or-later
"""B-spline curves: exact copies both ways, checked against an independent
Cox-de Boor evaluator (solver knot convention) and OpenCASCADE's own value()."""

import math
import unittest
from types import SimpleNamespace

import numpy as np

from .checks import (TOL, V, curve_sample_deviation, occt_curve, ring_poles, size_of,
                     wavy_weights, xyz)
from .support import convert
from . import reference_nurbs as ref

import Part

# (name, distinct knots, multiplicities, degree, periodic, rational)
CASES = [
    ("clamped rational, multiple interior knots", [0, 1, 2, 3.5, 5], [4, 1, 2, 3, 4], 3, False, True),
    ("unclamped uniform", list(range(12)), [1] * 12, 3, False, True),
    ("unclamped, partial end multiplicity", [0, 1, 2, 3, 4, 5, 6.5], [2, 1, 1, 1, 1, 3, 1], 3, False, False),
    ("clamped degree 1", [0, 0.5, 2], [2, 1, 2], 1, False, False),
    ("clamped degree 5 rational", [-1, 0.2, 3], [6, 2, 6], 5, False, True),
    ("periodic uniform", list(range(8)), [1] * 8, 3, True, False),
    ("periodic non-uniform rational, first knot x2", [0, 0.7, 2, 2.5, 4], [2, 1, 2, 1, 2], 3, True, True),
    ("periodic degree 2, first knot x2 (circle layout)", [0, 2, 4, 6.3], [2, 2, 2, 2], 2, True, True),
    ("periodic degree 4, first knot x3, interior x4", [0.5, 1.5, 2, 3, 4.1], [3, 4, 1, 2, 3], 4, True, True),
    ("periodic degree 1 polygon", [0, 1, 2.5, 3, 4, 5], [1] * 6, 1, True, False),
    ("periodic degree 5 from negative start", [-2, -1.2, 0, 0.3, 1.5, 2, 3, 4], [1, 2, 1, 1, 3, 1, 1, 1], 5, True, True),
]


def _case_arrays(distinct, mults, degree, periodic, rational):
    n = sum(mults[:-1]) if periodic else sum(mults) - degree - 1
    poles = ring_poles(n)
    weights = wavy_weights(n) if rational else np.ones(n)
    return poles, weights


def built_cases():
    """One namespace per case: name, poles (n, 3), weights (n,), curve (built
    through FreeCAD's API, not the code under test), distinct, mults, degree,
    periodic."""
    cases = []
    for name, distinct, mults, degree, periodic, rational in CASES:
        poles, weights = _case_arrays(distinct, mults, degree, periodic, rational)
        curve = occt_curve(poles, weights, distinct, mults, degree, periodic)
        cases.append(SimpleNamespace(name=name, poles=poles, weights=weights, curve=curve,
                                     distinct=distinct, mults=mults, degree=degree,
                                     periodic=periodic))
    return cases


class TestBSplineCurveCopies(unittest.TestCase):


    def test_occt_geometry_to_arrays_matches_reference(self):
        # The arrays, evaluated by the independent reference, must reproduce
        # OpenCASCADE's value().
        for case in built_cases():
            with self.subTest(case.name):
                arrays = convert.curve_arrays(case.curve)
                self.assertEqual(arrays["periodic"], case.periodic)
                self.assertEqual(arrays["degree"], case.degree)
                np.testing.assert_array_equal(arrays["poles"], case.poles)
                np.testing.assert_array_equal(arrays["weights"], case.weights)
                params = ref.sample_parameters(arrays["knots"], case.degree, case.periodic)
                self.assertLess(curve_sample_deviation(arrays, case.curve.value, params),
                                TOL * size_of(case.poles))

    def test_knot_vector_layout(self):
        for case in built_cases():
            with self.subTest(case.name):
                knots = convert.curve_arrays(case.curve)["knots"]
                pairs = list(zip(case.distinct, case.mults))
                if case.periodic:
                    expected = [k for k, m in pairs[:-1] for _ in range(m)] + [case.distinct[-1]]
                    self.assertEqual(len(knots), len(case.poles) + 1)
                else:
                    expected = [k for k, m in pairs for _ in range(m)]
                    self.assertEqual(len(knots), len(case.poles) + case.degree + 1)
                np.testing.assert_array_equal(knots, expected)

    def test_round_trip_keeps_everything(self):
        for case in built_cases():
            with self.subTest(case.name):
                original = case.curve
                arrays = convert.curve_arrays(original)
                rebuilt = convert.make_bspline_curve(**arrays)
                self.assertEqual(rebuilt.isPeriodic(), case.periodic)
                self.assertEqual(rebuilt.Degree, case.degree)
                self.assertEqual(rebuilt.getKnots(), original.getKnots())
                self.assertEqual(rebuilt.getMultiplicities(), original.getMultiplicities())
                self.assertEqual(rebuilt.getWeights(), original.getWeights())
                self.assertEqual([xyz(p).tolist() for p in rebuilt.getPoles()],
                                 [xyz(p).tolist() for p in original.getPoles()])
                again = convert.curve_arrays(rebuilt)
                for key in ("poles", "weights", "knots"):
                    np.testing.assert_array_equal(again[key], arrays[key])

    def test_arrays_to_geometry_matches_reference(self):
        # Direction solver -> FreeCAD: arrays written by hand in the solver
        # convention; the built curve must evaluate like the reference.
        knots = np.array([0.0, 0.0, 1.0, 1.5, 1.5, 3.0, 4.0])  # periodic, n = 6
        poles, weights = ring_poles(6), wavy_weights(6)
        curve = convert.make_bspline_curve(poles, weights, knots, 2, True)
        self.assertEqual(curve.getKnots(), [0.0, 1.0, 1.5, 3.0, 4.0])
        self.assertEqual(curve.getMultiplicities(), [2, 1, 2, 1, 2])
        arrays = dict(poles=poles, weights=weights, knots=knots, degree=2, periodic=True)
        params = ref.sample_parameters(knots, 2, True)
        self.assertLess(curve_sample_deviation(arrays, curve.value, params), TOL * size_of(poles))

    def test_first_span_uses_poles_0_to_degree(self):
        # The convention itself, measured on OpenCASCADE: moving a pole moves
        # the first non-empty span iff the pole index is in 0..degree.
        for case in [c for c in built_cases() if c.periodic]:
            with self.subTest(case.name):
                u = 0.5 * (case.distinct[0] + case.distinct[1])
                moved = []
                for j in range(len(case.poles)):
                    other = case.curve.copy()
                    other.setPole(j + 1, other.getPole(j + 1) + V(1, 0, 0))
                    if (other.value(u) - case.curve.value(u)).Length > 1e-9:
                        moved.append(j)
                self.assertEqual(moved, list(range(case.degree + 1)))

    def test_freecad_made_periodic_curves(self):
        # Periodic curves as FreeCAD users make them: interpolation through
        # closed data, then a knot inserted to multiplicity 2.
        points = [V(math.cos(a) * 3, math.sin(a) * 2, 0.4 * math.sin(2 * a))
                  for a in np.linspace(0, 2 * math.pi, 9)[:-1]]
        curve = Part.BSplineCurve()
        curve.interpolate(points, PeriodicFlag=True)
        curve.insertKnot(0.3 * curve.LastParameter, 2)
        arrays = convert.curve_arrays(curve)
        self.assertTrue(arrays["periodic"])
        params = ref.sample_parameters(arrays["knots"], arrays["degree"], True)
        self.assertLess(curve_sample_deviation(arrays, curve.value, params), TOL * size_of(arrays["poles"]))

    def test_constant_weights_come_back_as_ones(self):
        # OpenCASCADE stores a constant weight vector as non-rational: same curve.
        poles = ring_poles(5)
        curve = convert.make_bspline_curve(poles, np.full(5, 2.0), [0] * 4 + [1] + [2] * 4, 3)
        self.assertEqual(convert.curve_arrays(curve)["weights"].tolist(), [1.0] * 5)


class TestBSplineCurveEdges(unittest.TestCase):

    def test_edge_on_sub_range_is_cut_exactly(self):
        poles, weights = ring_poles(8), wavy_weights(8)
        curve = occt_curve(poles, weights, [0, 1, 2, 3, 5], [4, 1, 2, 1, 4], 3, False)
        arrays = convert.curve_arrays(Part.Edge(curve, 0.4, 2.7))
        self.assertEqual(ref.domain(arrays["knots"], 3, False), (0.4, 2.7))
        params = ref.sample_parameters(arrays["knots"], 3, False)
        self.assertLess(curve_sample_deviation(arrays, curve.value, params), TOL * size_of(poles))

    def test_periodic_edge_across_the_seam(self):
        poles = ring_poles(7)
        curve = occt_curve(poles, np.ones(7), list(range(8)), [1] * 8, 3, True)
        arrays = convert.curve_arrays(Part.Edge(curve, 5.5, 8.5))
        self.assertFalse(arrays["periodic"])
        params = ref.sample_parameters(arrays["knots"], 3, False)
        self.assertLess(curve_sample_deviation(arrays, curve.value, params), TOL * size_of(poles))

    def test_full_periodic_edge_stays_periodic(self):
        poles = ring_poles(7)
        curve = occt_curve(poles, wavy_weights(7), list(range(8)), [1] * 8, 3, True)
        arrays = convert.curve_arrays(curve.toShape())
        self.assertTrue(arrays["periodic"])
        np.testing.assert_array_equal(arrays["poles"], poles)

    def test_bezier_curve(self):
        bezier = Part.BezierCurve()
        bezier.setPoles([V(0, 0, 0), V(1, 2, 0), V(3, 2, 1), V(4, 0, 0)])
        bezier.setWeight(2, 1.7)
        arrays = convert.curve_arrays(bezier)
        self.assertEqual(arrays["knots"].tolist(), [0.0] * 4 + [1.0] * 4)
        params = ref.sample_parameters(arrays["knots"], 3, False)
        self.assertLess(curve_sample_deviation(arrays, bezier.value, params), TOL * 4)

    def test_placed_edge_uses_its_placement(self):
        poles = ring_poles(6)
        curve = occt_curve(poles, wavy_weights(6), [0, 1, 2, 3], [4, 1, 1, 4], 3, False)
        edge = Part.Edge(curve)
        import FreeCAD
        edge.Placement = FreeCAD.Placement(V(5, -2, 1), FreeCAD.Rotation(V(1, 1, 0), 40))
        arrays = convert.curve_arrays(edge)
        params = ref.sample_parameters(arrays["knots"], 3, False)
        self.assertLess(curve_sample_deviation(arrays, edge.valueAt, params), TOL * size_of(arrays["poles"]))


if __name__ == "__main__":
    unittest.main()
