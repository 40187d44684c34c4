# SPDX-License-Identifier: GPL-3.0-or-later
"""solver_cpp/src/trimming.cpp through the binding: validation of trimming loops,
point classification, and element rules over the material only (§7.2).

References are independent of the code under test: point sides from the
analytic circles, and integrals of monomials over the polygons by Green's
theorem (a line integral along the polygon edges, exact with Gauss-Legendre).
"""
import unittest

import numpy as np

import DNurbsWorkbench.solver as S

DOMAIN = np.array([[0.0, 0.0], [1.0, 1.0]])
MONOMIALS = ((0, 0), (2, 3), (6, 6), (5, 1))


def core():
    return S._core()


def circle(center, radius, n, clockwise=False):
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    if clockwise:
        t = -t
    return np.c_[center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)]


def green(polygons, a, b):
    """Integral of u^a v^b over the oriented polygons: the loop integral of
    u^(a+1) v^b / (a+1) dv (outer loop counter-clockwise, holes clockwise)."""
    g, w = np.polynomial.legendre.leggauss(20)
    g, w = 0.5 * (g + 1.0), 0.5 * w
    total = 0.0
    for P in polygons:
        Q = np.roll(P, -1, axis=0)
        u = P[:, 0, None] + (Q[:, 0] - P[:, 0])[:, None] * g
        v = P[:, 1, None] + (Q[:, 1] - P[:, 1])[:, None] * g
        total += np.sum(u ** (a + 1) * v ** b / (a + 1) * w * (Q[:, 1] - P[:, 1])[:, None])
    return total


def grid_boxes(n):
    return np.array([[i / n, j / n, (i + 1) / n, (j + 1) / n] for i in range(n) for j in range(n)])


def integrate(rules, a, b):
    return sum(np.sum(w * p[:, 0] ** a * p[:, 1] ** b) for p, w, *_ in rules if len(w))


@unittest.skipUnless(S.available(), "solver not built")
class RegionTest(unittest.TestCase):
    def annulus(self, n=2000):
        return core().TrimRegion([circle((0.5, 0.5), 0.4, n), circle((0.47, 0.52), 0.2, n)], DOMAIN, 1e-9)

    def test_loops_are_oriented_outer_ccw_holes_cw(self):
        region = core().TrimRegion([circle((0.5, 0.5), 0.4, 64, clockwise=True),
                                    circle((0.5, 0.5), 0.1, 64)], DOMAIN, 1e-9)
        areas = [green([region.loop(i)], 0, 0) for i in range(region.loop_count)]
        self.assertGreater(areas[0], 0.0)
        self.assertLess(areas[1], 0.0)
        self.assertAlmostEqual(region.area, areas[0] + areas[1], places=14)

    def test_sides_match_the_analytic_annulus(self):
        region = self.annulus(4000)
        points = np.random.RandomState(3).rand(100000, 2)
        r_out = np.hypot(points[:, 0] - 0.5, points[:, 1] - 0.5)
        r_in = np.hypot(points[:, 0] - 0.47, points[:, 1] - 0.52)
        # An inscribed 4000-gon lies within 0.4 (1 - cos(pi / 4000)) < 1.3e-7 of its circle.
        clear = (np.abs(r_out - 0.4) > 2e-7) & (np.abs(r_in - 0.2) > 2e-7)
        expected = np.where((r_out < 0.4) & (r_in > 0.2), 1, -1)
        sides = region.sides(points)
        np.testing.assert_array_equal(sides[clear], expected[clear])

    def test_points_on_a_loop_are_on_the_boundary(self):
        square = np.array([[0.25, 0.25], [0.75, 0.25], [0.75, 0.75], [0.25, 0.75]])
        region = core().TrimRegion([square], DOMAIN, 1e-9)
        for u, v in ((0.5, 0.25), (0.25, 0.25), (0.75, 0.6)):
            self.assertEqual(region.side(u, v), 0)
        self.assertEqual(region.side(0.5, 0.5), 1)
        self.assertEqual(region.side(0.1, 0.5), -1)

    def test_bad_loops_raise_value_errors_naming_the_loop(self):
        square = np.array([[0.2, 0.2], [0.8, 0.2], [0.8, 0.8], [0.2, 0.8]])
        cases = {
            "crosses or touches itself": [np.array([[0.1, 0.1], [0.9, 0.9], [0.9, 0.1], [0.1, 0.9]])],
            "hole 1 and hole 2 cross or touch": [circle((0.5, 0.5), 0.45, 60), circle((0.4, 0.5), 0.1, 60),
                                                 circle((0.55, 0.5), 0.1, 60)],
            "the outer loop and hole 1 cross or touch": [square, circle((0.8, 0.5), 0.1, 60)],
            "leaves the parameter domain": [circle((0.5, 0.5), 0.6, 60)],
            "hole 1 lies outside the outer loop": [square, circle((0.9, 0.9), 0.05, 30)],
            "nested holes are not supported": [circle((0.5, 0.5), 0.45, 60), circle((0.5, 0.5), 0.3, 60),
                                               circle((0.5, 0.5), 0.1, 60)],
            "fewer than 3 distinct vertices": [np.array([[0.1, 0.1], [0.5, 0.5], [0.1, 0.1]])],
            "encloses no area": [np.array([[0.1, 0.1], [0.9, 0.1], [0.5, 0.1 + 1e-16]])],
            "folds back on itself": [np.array([[0.1, 0.1], [0.9, 0.1], [0.5, 0.1], [0.5, 0.8]])],
        }
        for expected, loops in cases.items():
            with self.subTest(expected), self.assertRaises(ValueError) as caught:
                core().TrimRegion(loops, DOMAIN, 1e-9)
            self.assertIn(expected, str(caught.exception))


@unittest.skipUnless(S.available(), "solver not built")
class RuleTest(unittest.TestCase):
    def setUp(self):
        self.loops = {
            "annulus": [circle((0.5, 0.5), 0.4, 16000), circle((0.47, 0.52), 0.2, 8000)],
            "triangle": [np.array([[0.1, 0.1], [0.9, 0.2], [0.3, 0.85]])],
            # vertices on element sides and a side along an element line
            "grid-aligned": [np.array([[0.125, 0.125], [0.5, 0.125], [0.875, 0.125], [0.75, 0.5],
                                       [0.5, 0.875], [0.25, 0.5]])],
        }
        self.boxes = grid_boxes(8)

    def errors(self, name, depth, leaf):
        region = core().TrimRegion(self.loops[name], DOMAIN, 1e-9)
        polygons = [region.loop(i) for i in range(region.loop_count)]
        rules = region.rules(self.boxes, [5, 5], depth, leaf, 12)
        return [abs(integrate(rules, a, b) - green(polygons, a, b)) / abs(green(polygons, a, b))
                for a, b in MONOMIALS], rules

    def test_slices_integrate_polygons_to_their_deflection(self):
        # 16000-gon: deflection 0.4 (1 - cos(pi / 16000)) = 7.7e-9, 2e-8 of the area. Straight
        # sides: exact up to u^6 v^6, whose slices have degree 13 > 2 x 5 - 1 in the outer parameter.
        for name, tolerance in (("annulus", 1e-7), ("triangle", 1e-10), ("grid-aligned", 1e-10)):
            for depth in (0, 1, 2):
                with self.subTest(name=name, depth=depth):
                    errors, _ = self.errors(name, depth, "slices")
                    self.assertLess(max(errors), tolerance)

    def test_triangles_are_exact_on_polygons(self):
        for name in self.loops:
            errors, _ = self.errors(name, 1, "triangles")
            self.assertLess(max(errors), 1e-13, name)

    def test_the_papers_point_rule_converges_with_depth(self):
        # Points outside dropped (§7.2): first order in the cell size, not monotone.
        errors = [max(self.errors("annulus", depth, "points")[0]) for depth in (0, 3, 6)]
        self.assertGreater(errors[0], 1e-4)
        self.assertLess(errors[1], errors[0])
        self.assertLess(errors[2], errors[0] / 50.0)

    def test_rule_status_and_weights(self):
        _, rules = self.errors("triangle", 1, "slices")
        region = core().TrimRegion(self.loops["triangle"], DOMAIN, 1e-9)
        for box, (points, weights, status, *_counts) in zip(self.boxes, rules):
            self.assertTrue(np.all(weights > 0))
            if len(points):
                self.assertTrue(np.all(points >= box[:2] - 1e-15) and np.all(points <= box[2:] + 1e-15))
            centre = 0.5 * (box[:2] + box[2:])
            if status == -1:
                self.assertEqual(len(points), 0)
            elif status == 1:
                self.assertEqual(len(points), 25)
                self.assertEqual(region.side(*centre), 1)
                self.assertAlmostEqual(weights.sum(), (box[2] - box[0]) * (box[3] - box[1]), places=15)

    def test_bad_options(self):
        region = core().TrimRegion(self.loops["triangle"], DOMAIN, 1e-9)
        for args, expected in ((([0, 5], 1, "slices", 12), "Gauss points"),
                               (([5, 5], -1, "slices", 12), "depth"),
                               (([5, 5], 1, "nearest", 12), "leaf")):
            with self.subTest(expected), self.assertRaises(ValueError) as caught:
                region.rules(self.boxes, *args)
            self.assertIn(expected, str(caught.exception))


if __name__ == "__main__":
    unittest.main()
