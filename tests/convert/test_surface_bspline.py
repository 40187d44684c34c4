# SPDX-License-Identifier: GPL-3.0-or-later
"""B-spline and Bezier surfaces: exact copies, periodic in u and/or v,
rational, multiple knots, unclamped; faces cut to their bounds."""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from .checks import TOL, V, size_of, surface_sample_deviation, xyz
from .support import convert
from . import reference_nurbs as ref

# (name, (knots_u, mults_u, degree_u, periodic_u), (knots_v, mults_v, degree_v, periodic_v), rational)
CASES = [
    ("clamped rational, multiple knots",
     ([0, 1, 2.5, 3], [3, 2, 1, 3], 2, False), ([0, 0.5, 2], [4, 3, 4], 3, False), True),
    ("unclamped u, clamped v",
     (list(range(9)), [1] * 9, 3, False), ([-1, 0, 1], [3, 1, 3], 2, False), False),
    ("periodic u non-uniform, first knot x2",
     ([0, 0.7, 2, 2.5, 4], [2, 1, 2, 1, 2], 3, True), ([0, 1, 3], [3, 1, 3], 2, False), True),
    ("periodic both (torus-like), multiple knots",
     ([0, 1, 2, 3.5, 4], [1, 2, 1, 1, 1], 2, True), ([-1, 0, 0.5, 2], [2, 1, 2, 2], 3, True), True),
    ("periodic v only, degree 4",
     ([0, 1], [2, 2], 1, False), ([0, 1, 2, 3, 4, 5, 6], [3, 1, 1, 4, 1, 2, 3], 4, True), True),
]


def _count(knots, mults, degree, periodic):
    return sum(mults[:-1]) if periodic else sum(mults) - degree - 1


def _net(nu, nv):
    """Wavy tube-like pole net: shape (nu, nv, 3), weights (nu, nv)."""
    a = 2 * math.pi * np.arange(nu)[:, None] / nu
    b = 2 * math.pi * np.arange(nv)[None, :] / nv
    r = 3.0 + np.cos(b) + 0.2 * np.sin(2 * a)
    poles = np.stack([r * np.cos(a), r * np.sin(a), np.sin(b) + 0.1 * a * b], axis=-1)
    weights = 0.7 + 0.4 * np.abs(np.sin(1.3 * a + 2.1 * b + 0.2))
    return poles, weights


def occt_surface(case):
    name, (ku, mu, du, pu), (kv, mv, dv, pv), rational = case
    nu, nv = _count(ku, mu, du, pu), _count(kv, mv, dv, pv)
    poles, weights = _net(nu, nv)
    if not rational:
        weights = np.ones((nu, nv))
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots([[V(*p) for p in row] for row in poles], mu, mv, ku, kv,
                                     pu, pv, du, dv, weights.tolist())
    return surface, poles, weights


def _params(arrays, name, count=9):
    return ref.sample_parameters(arrays["knots_" + name], arrays["degree_" + name],
                                 arrays["periodic_" + name], count=count)


class TestBSplineSurfaces(unittest.TestCase):

    def test_copy_matches_reference(self):
        for case in CASES:
            with self.subTest(case[0]):
                surface, poles, weights = occt_surface(case)
                arrays = convert.surface_arrays(surface)
                np.testing.assert_array_equal(arrays["poles"], poles)
                np.testing.assert_array_equal(arrays["weights"], weights)
                self.assertEqual((arrays["periodic_u"], arrays["periodic_v"]), (case[1][3], case[2][3]))
                dev = surface_sample_deviation(arrays, surface.value, _params(arrays, "u"),
                                               _params(arrays, "v"))
                self.assertLess(dev, TOL * size_of(poles))

    def test_round_trip_keeps_everything(self):
        for case in CASES:
            with self.subTest(case[0]):
                surface, _, _ = occt_surface(case)
                arrays = convert.surface_arrays(surface)
                rebuilt = convert.make_bspline_surface(**arrays)
                for getter in ("getUKnots", "getVKnots", "getUMultiplicities",
                               "getVMultiplicities", "getWeights", "isUPeriodic", "isVPeriodic"):
                    self.assertEqual(getattr(rebuilt, getter)(), getattr(surface, getter)(), getter)
                self.assertEqual((rebuilt.UDegree, rebuilt.VDegree), (surface.UDegree, surface.VDegree))
                again = convert.surface_arrays(rebuilt)
                for key in ("poles", "weights", "knots_u", "knots_v"):
                    np.testing.assert_array_equal(again[key], arrays[key])

    def test_face_cut_in_v_keeps_u_periodic(self):
        surface, poles, _ = occt_surface(CASES[2])
        arrays = convert.surface_arrays(surface.toShape(0.0, 4.0, 0.4, 2.2))
        self.assertTrue(arrays["periodic_u"])
        self.assertFalse(arrays["periodic_v"])
        np.testing.assert_array_equal(arrays["knots_u"], convert.surface_arrays(surface)["knots_u"])
        self.assertEqual(ref.domain(arrays["knots_v"], arrays["degree_v"], False), (0.4, 2.2))
        dev = surface_sample_deviation(arrays, surface.value, _params(arrays, "u"), _params(arrays, "v"))
        self.assertLess(dev, TOL * size_of(poles))

    def test_face_cut_across_the_seam(self):
        surface, poles, _ = occt_surface(CASES[3])
        arrays = convert.surface_arrays(surface, bounds=(3.0, 5.5, -1.0, 2.0))
        self.assertFalse(arrays["periodic_u"])
        self.assertTrue(arrays["periodic_v"])
        self.assertEqual(ref.domain(arrays["knots_u"], 2, False), (3.0, 5.5))
        dev = surface_sample_deviation(arrays, surface.value, _params(arrays, "u"), _params(arrays, "v"))
        self.assertLess(dev, TOL * size_of(poles))

    def test_face_of_placed_shape(self):
        surface, poles, _ = occt_surface(CASES[0])
        face = surface.toShape()
        face.Placement = FreeCAD.Placement(V(3, -1, 2), FreeCAD.Rotation(V(0, 1, 1), 70))
        arrays = convert.surface_arrays(face)
        dev = surface_sample_deviation(arrays, face.valueAt, _params(arrays, "u"), _params(arrays, "v"))
        self.assertLess(dev, TOL * size_of(arrays["poles"]))
        self.assertFalse(arrays["trimmed"])

    def test_bezier_surface(self):
        bezier = Part.BezierSurface()
        bezier.increase(3, 2)
        for i in range(4):
            for j in range(3):
                bezier.setPole(i + 1, j + 1, V(i, j, math.sin(i + 2 * j)), 0.5 + 0.2 * (i + j))
        arrays = convert.surface_arrays(bezier)
        self.assertEqual(arrays["knots_u"].tolist(), [0.0] * 4 + [1.0] * 4)
        dev = surface_sample_deviation(arrays, bezier.value, _params(arrays, "u"), _params(arrays, "v"))
        self.assertLess(dev, TOL * size_of(arrays["poles"]))


if __name__ == "__main__":
    unittest.main()
