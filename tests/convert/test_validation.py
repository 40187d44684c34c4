# SPDX-License-Identifier: GPL-3.0-or-later
"""Bad input raises ValueError (ConversionError) naming what is wrong."""

import math
import unittest

import numpy as np

import Part

from .checks import V, ring_poles
from .support import convert

NAN, INF = float("nan"), float("inf")


def good_curve():
    """Valid clamped cubic: 5 poles, knots [0]*4 + [1] + [2]*4."""
    return dict(poles=ring_poles(5), weights=np.ones(5),
                knots=np.array([0, 0, 0, 0, 1, 2, 2, 2, 2], dtype=float), degree=3, periodic=False)


def good_surface():
    """Valid 3 x 4 surface, degrees (2, 3)."""
    poles = np.array([[[i, j, (i * j) % 3] for j in range(4)] for i in range(3)], dtype=float)
    return dict(poles=poles, weights=np.ones((3, 4)), knots_u=[0, 0, 0, 1, 1, 1],
                knots_v=[0, 0, 0, 0, 1, 1, 1, 1], degree_u=2, degree_v=3)


class TestCurveArrays(unittest.TestCase):

    def assert_bad(self, pattern, **changes):
        arrays = dict(good_curve(), **changes)
        with self.assertRaisesRegex(convert.ConversionError, pattern):
            convert.make_bspline_curve(**arrays)

    def test_the_good_case_is_good(self):
        self.assertEqual(convert.make_bspline_curve(**good_curve()).NbPoles, 5)

    def test_poles(self):
        poles = ring_poles(5)
        poles[2, 1] = NAN
        self.assert_bad(r"poles must be finite; poles\[2, 1\] = nan", poles=poles)
        poles[2, 1] = INF
        self.assert_bad("poles must be finite", poles=poles)
        self.assert_bad(r"poles must have shape \(n, 3\), got \(5, 2\)", poles=ring_poles(5)[:, :2])
        self.assert_bad(r"poles must have shape", poles=np.zeros(15))
        self.assert_bad("poles is not a numeric array", poles=[[0, 0, 0], [1, 1]] + [[0, 0, 0]] * 3)
        self.assert_bad("too few", poles=ring_poles(3), weights=np.ones(3),
                        knots=[0, 0, 0, 0, 1, 1, 1])

    def test_weights(self):
        self.assert_bad(r"weights must be > 0; weights\[1\] = 0\.0", weights=[1, 0, 1, 1, 1])
        self.assert_bad(r"weights must be > 0; weights\[4\] = -2\.0", weights=[1, 1, 1, 1, -2])
        self.assert_bad("weights must be finite", weights=[1, NAN, 1, 1, 1])
        self.assert_bad(r"weights must have shape \(5,\)", weights=[1, 1, 1])

    def test_knots(self):
        self.assert_bad(r"knots must be non-decreasing; knots\[4\] = 1\.5 > knots\[5\] = 1\.0",
                        knots=[0, 0, 0, 0, 1.5, 1, 2, 2, 2])
        self.assert_bad("knots must be finite", knots=[0, 0, 0, 0, NAN, 2, 2, 2, 2])
        self.assert_bad(r"9 values \(n \+ degree \+ 1", knots=[0, 0, 0, 0, 1, 2, 2, 2])
        self.assert_bad("interior knot 1.0 has multiplicity 4, above degree = 3",
                        poles=ring_poles(8), weights=np.ones(8),
                        knots=[0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2])
        self.assert_bad(r"end knot 0.0 has multiplicity 5, above degree \+ 1 = 4",
                        poles=ring_poles(6), weights=np.ones(6),
                        knots=[0, 0, 0, 0, 0, 1, 2, 2, 2, 2])
        self.assert_bad("empty parameter domain", knots=[0, 1, 1, 1, 1, 1, 1, 1, 2])

    def test_periodic_knots(self):
        periodic = dict(poles=ring_poles(5), weights=np.ones(5), degree=3, periodic=True)
        with self.assertRaisesRegex(ValueError, r"periodic: n \+ 1"):
            convert.make_bspline_curve(knots=list(range(10)), **periodic)
        with self.assertRaisesRegex(ValueError, "closing knot"):
            convert.make_bspline_curve(knots=[0, 1, 2, 3, 3, 3], **periodic)
        with self.assertRaisesRegex(ValueError, "periodic knot 1.0 has multiplicity 4, above degree = 3"):
            convert.make_bspline_curve(knots=[0, 1, 1, 1, 1, 3], **periodic)
        self.assertTrue(convert.make_bspline_curve(knots=[0, 1, 1, 1, 2, 3], **periodic).isPeriodic())

    def test_degree(self):
        self.assert_bad(r"degree 0 is outside 1\.\.25 \(the limit of OpenCASCADE\)", degree=0)
        self.assert_bad(r"degree 26 is outside 1\.\.25", degree=26)
        self.assert_bad("degree must be an integer", degree=2.5)
        self.assert_bad("degree must be an integer", degree="3")
        self.assert_bad("degree must be an integer", degree=True)
        self.assert_bad("periodic must be True or False", periodic="yes")
        self.assert_bad("periodic must be True or False", periodic=[True])
        with self.assertRaisesRegex(ValueError, r"degree 6 is outside 1\.\.5 \(the limit of the solver\)"):
            convert.check_curve_arrays(ring_poles(7), np.ones(7), [0] * 7 + [1] * 7, 6,
                                       max_degree=convert.SOLVER_MAX_DEGREE)

    def test_solver_degree_limit_on_conversion(self):
        curve = Part.BSplineCurve()
        curve.buildFromPolesMultsKnots([V(i, i * i % 3, 0) for i in range(7)], [7, 7], [0, 1], False, 6)
        self.assertEqual(convert.curve_arrays(curve)["degree"], 6)
        with self.assertRaisesRegex(ValueError, "limit of the solver"):
            convert.curve_arrays(curve, max_degree=convert.SOLVER_MAX_DEGREE)


class TestSurfaceArrays(unittest.TestCase):

    def assert_bad(self, pattern, **changes):
        with self.assertRaisesRegex(convert.ConversionError, pattern):
            convert.make_bspline_surface(**dict(good_surface(), **changes))

    def test_the_good_case_is_good(self):
        self.assertEqual(convert.make_bspline_surface(**good_surface()).NbUPoles, 3)

    def test_shapes_and_values(self):
        surface = good_surface()
        self.assert_bad(r"poles must have shape \(nu, nv, 3\), got \(3, 4, 2\)",
                        poles=surface["poles"][..., :2])
        self.assert_bad(r"weights must have shape \(3, 4\)", weights=np.ones((4, 3)))
        weights = np.ones((3, 4))
        weights[1, 2] = -1
        self.assert_bad(r"weights\[1, 2\] = -1\.0", weights=weights)
        poles = surface["poles"].copy()
        poles[0, 3, 2] = INF
        self.assert_bad(r"poles\[0, 3, 2\] = inf", poles=poles)
        self.assert_bad("knots_u must be a flat vector of 6 values", knots_u=[0, 0, 1, 1])
        self.assert_bad("knots_v must be non-decreasing", knots_v=[0, 0, 0, 0, 1, 1, 0.5, 1])
        self.assert_bad("degree_v 0 is outside", degree_v=0)


class TestUnsupportedGeometry(unittest.TestCase):

    def test_offset_curve_named(self):
        offset = Part.OffsetCurve(Part.Circle(), 0.5, V(0, 0, 1))
        with self.assertRaisesRegex(convert.UnsupportedGeometryError, "OffsetCurve"):
            convert.curve_arrays(offset)

    def test_offset_surface_named(self):
        offset = Part.OffsetSurface(Part.Sphere(), 0.2)
        with self.assertRaisesRegex(convert.UnsupportedGeometryError, "OffsetSurface"):
            convert.surface_arrays(offset)

    def test_wrong_kinds_of_input(self):
        with self.assertRaisesRegex(ValueError, "got a Wire"):
            convert.curve_arrays(Part.makePolygon([V(0, 0, 0), V(1, 0, 0), V(1, 1, 0)]))
        with self.assertRaisesRegex(ValueError, "got a Solid"):
            convert.surface_arrays(Part.makeBox(1, 1, 1))
        with self.assertRaisesRegex(ValueError, "str"):
            convert.curve_arrays("Edge1")
        with self.assertRaisesRegex(ValueError, "Plane"):
            convert.curve2d_arrays(Part.Plane())
        with self.assertRaisesRegex(ValueError, "list"):
            convert.surface_arrays([1, 2, 3])

    def test_degenerated_edge(self):
        pole_edge = [e for e in Part.makeSphere(1).Edges if e.Degenerated][0]
        with self.assertRaisesRegex(ValueError, "degenerated edge"):
            convert.curve_arrays(pole_edge)

    def test_unbounded_surfaces_without_bounds(self):
        for surface in (Part.Plane(), Part.Cone(), Part.Cylinder()):
            with self.subTest(type(surface).__name__):
                with self.assertRaisesRegex(ValueError, f"{type(surface).__name__}.*unbounded"):
                    convert.surface_arrays(surface)

    def test_bounds_outside_a_bspline_domain(self):
        surface = convert.make_bspline_surface(**good_surface())
        with self.assertRaisesRegex(ValueError, "u range .* leaves the surface's domain"):
            convert.surface_arrays(surface, bounds=(-1.0, 0.5, 0.0, 1.0))
        with self.assertRaisesRegex(ValueError, r"empty parameter range .* \(v\)"):
            convert.surface_arrays(surface, bounds=(0.0, 1.0, 0.5, 0.5))

    def test_errors_are_value_errors(self):
        for error in (convert.ConversionError, convert.UnsupportedGeometryError,
                      convert.InexactConversionError):
            self.assertTrue(issubclass(error, ValueError))
        self.assertTrue(math.isfinite(convert.MAX_DEGREE))


if __name__ == "__main__":
    unittest.main()
