# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/morph.py: the paper's Fig. 7 (two ellipses, the second turned by 90 degrees) and
Fig. 8 (two polygons), checked against analytic areas, an independent Green's-theorem
quadrature, the point-by-point average, and a segment-intersection test."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry.morph import morph

V = FreeCAD.Vector
A_AXIS, B_AXIS = 3.0, 1.0
ELLIPSE_AREA = math.pi * A_AXIS * B_AXIS
GAUSS = np.polynomial.legendre.leggauss(24)


# --- independent measurements ------------------------------------------------------

def green_area(edge):
    """Signed area enclosed by a closed edge, 1/2 closed-integral (x dy - y dx), by
    Gauss-Legendre quadrature of the curve's own derivative between its knots."""
    curve = edge.Curve
    first, last = edge.ParameterRange
    breaks = sorted({first, last} | {k for k in getattr(curve, "getKnots", lambda: [])()
                                     if first < k < last})
    if len(breaks) == 2:
        breaks = list(np.linspace(first, last, 17))
    total = 0.0
    for a, b in zip(breaks, breaks[1:]):
        for x, w in zip(*GAUSS):
            point, tangent = curve.getD1(0.5 * (a + b) + 0.5 * (b - a) * x)
            total += 0.5 * (b - a) * w * 0.5 * (point.x * tangent.y - point.y * tangent.x)
    return total


def polygon_area(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def crossings(edge, samples=401):
    """Proper intersections between non-adjacent segments of a fine polyline through the
    closed edge (orientation tests, O(n^2), no use of the curve's structure)."""
    first, last = edge.ParameterRange
    p = np.array([tuple(edge.valueAt(first + (last - first) * (k + 0.37) / samples))[:2]
                  for k in range(samples)])
    q = np.roll(p, -1, axis=0)

    def side(a, b, c):
        # Points on one straight edge are collinear up to rounding: treat |sin| < 1e-9 as 0.
        u, w = b - a, c - a
        cross = u[..., 0] * w[..., 1] - u[..., 1] * w[..., 0]
        scale = np.linalg.norm(u, axis=-1) * np.linalg.norm(w, axis=-1)
        return np.where(np.abs(cross) <= 1e-9 * scale, 0.0, np.sign(cross))

    count = 0
    for i in range(samples - 2):
        j = np.arange(i + 2, samples - (1 if i == 0 else 0))
        cut_i = side(p[i], q[i], p[j]) * side(p[i], q[i], q[j]) < 0
        cut_j = side(p[j], q[j], p[i][None]) * side(p[j], q[j], q[i][None]) < 0
        count += int(np.sum(cut_i & cut_j))
    return count


def ellipses():
    a = Part.Ellipse(V(0, 0, 0), A_AXIS, B_AXIS).toShape()
    b = a.copy()
    b.rotate(V(0, 0, 0), V(0, 0, 1), 90)
    return a, b


def reference_curve(edge):
    """The edge's NURBS by OpenCASCADE's own conversion, parameter mapped to [0, 1]."""
    curve = edge.toNurbs().Edges[0].Curve
    first, last = edge.ParameterRange
    return lambda v: np.array(tuple(curve.value(first + (last - first) * v)))


def polygon(points, z=0.0):
    return Part.makePolygon([V(x, y, z) for x, y in points] + [V(points[0][0], points[0][1], z)])


ARROW = [(0, -1), (3, -1), (3, -2), (5, 0), (3, 2), (3, 1), (0, 1)]  # 7 vertices: a 3 x 7 net


def transformed(points, degrees, sx=1.0, sy=1.0, dx=0.0, dy=0.0):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return [(c * sx * x - s * sy * y + dx, s * sx * x + c * sy * y + dy) for x, y in points]


HELICAL = dict(tension=(0.0, 0.0), rigidity=(1000.0, 0.0, 0.0), preserve_rotation=True)


class TestEllipsesLinear(unittest.TestCase):
    """Fig. 7(b): alpha11 = 1000, everything else 0."""

    @classmethod
    def setUpClass(cls):
        cls.a, cls.b = ellipses()
        cls.m = morph(cls.a, cls.b)

    def test_the_net_is_the_papers_3_by_6(self):
        self.assertEqual((self.m.surface.NbUPoles, self.m.surface.NbVPoles), (3, 6))
        self.assertTrue(self.m.surface.isVPeriodic())
        self.assertAlmostEqual(self.m.angles[0], 90.0, places=9)
        self.assertEqual(self.m.report["compatibility"], "exact")

    def test_mid_section_has_half_the_area(self):
        # S(1/2) = (a + R b)/2 = (I + R)/2 a, and det((I + R90)/2) = 1/2 exactly.
        area = green_area(self.m.section(0.5))
        self.assertAlmostEqual(abs(green_area(self.a)) / ELLIPSE_AREA, 1.0, places=12)
        self.assertAlmostEqual(abs(area) / ELLIPSE_AREA, 0.5, places=9)

    def test_mid_section_is_the_point_by_point_average(self):
        ra, rb = reference_curve(self.a), reference_curve(self.b)
        section = self.m.section(0.5)
        first, last = section.ParameterRange
        worst = max(np.linalg.norm(np.array(tuple(section.valueAt(first + (last - first) * v)))
                                   - 0.5 * (ra(v) + rb(v))) for v in np.linspace(0, 1, 97))
        self.assertLess(worst, 1e-9)

    def test_mid_section_lies_on_the_mapped_ellipse(self):
        # Parametrization-free: L^-1 p is a unit vector for L = (I + R90)/2 diag(a, b).
        L = 0.5 * np.array([[1.0, -1.0], [1.0, 1.0]]) @ np.diag([A_AXIS, B_AXIS])
        points = np.array([tuple(p)[:2] for p in self.m.section(0.5).discretize(200)])
        radii = np.linalg.norm(np.linalg.solve(L, points.T), axis=0)
        self.assertLess(np.abs(radii - 1.0).max(), 1e-9)

    def test_sections_are_the_surface_iso_curves_in_the_plane(self):
        lift = self.m.report["heights"][-1]
        for t in (0.0, 0.3, 0.5, 1.0):
            iso = self.m.surface.uIso(t)
            section = self.m.section_curve(t)
            for v in np.linspace(0, 1, 13):
                on_surface = self.m.surface.value(t, v)
                self.assertLess((section.value(v) + V(0, 0, lift * t) - on_surface).Length, 1e-12)
                self.assertLess((iso.value(v) - on_surface).Length, 1e-12)
            self.assertLess(max(abs(p.z) for p in section.getPoles()), 1e-12)

    def test_end_sections_are_the_inputs(self):
        for t, shape in ((0.0, self.a), (1.0, self.b)):
            section = self.m.section(t)
            gap = max(shape.distToShape(Part.Vertex(p))[0] for p in section.discretize(60))
            self.assertLess(gap, 1e-9)

    def test_rigidity_alone_gives_the_same_linear_blend(self):
        stiff = morph(self.a, self.b, tension=(0.0, 0.0), rigidity=(1000.0, 0.0, 0.0))
        self.assertAlmostEqual(abs(green_area(stiff.section(0.5))) / ELLIPSE_AREA, 0.5, places=9)


class TestEllipsesHelical(unittest.TestCase):
    """Fig. 7(c, d): beta11 = 1000 with the rotation-preserving constraint."""

    @classmethod
    def setUpClass(cls):
        cls.a, cls.b = ellipses()
        cls.m = morph(cls.a, cls.b, **HELICAL)

    def test_sections_keep_the_area(self):
        for t in (0.25, 0.5, 0.75):
            ratio = abs(green_area(self.m.section(t))) / ELLIPSE_AREA
            self.assertLess(abs(ratio - 1.0), 0.01, t)
            self.assertAlmostEqual(ratio, 1.0, places=9)  # measured: exact to rounding

    def test_mid_section_is_the_ellipse_turned_by_45_degrees(self):
        L = np.array([[math.cos(math.pi / 4), -math.sin(math.pi / 4)],
                      [math.sin(math.pi / 4), math.cos(math.pi / 4)]]) @ np.diag([A_AXIS, B_AXIS])
        points = np.array([tuple(p)[:2] for p in self.m.section(0.5).discretize(200)])
        radii = np.linalg.norm(np.linalg.solve(L, points.T), axis=0)
        self.assertLess(np.abs(radii - 1).max(), 1e-9)

    def test_mid_section_leaves_the_convex_hull_of_the_ends(self):
        # Fig. 7(c): along (1, 1)/sqrt(2) the ends reach sqrt(9/2 + 1/2) = sqrt(5); the
        # turned ellipse reaches its semi-major axis 3.
        d = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
        reach = max(np.array(tuple(p)) @ d for p in self.m.section(0.5).discretize(400))
        self.assertGreater(reach, math.sqrt(5.0) + 0.7)
        self.assertAlmostEqual(reach, A_AXIS, places=4)

    def test_radial_constraint_leaves_the_arc_position_to_the_energy(self):
        m = morph(self.a, self.b, rotation_constraint="radial", **HELICAL)
        ratio = abs(green_area(m.section(0.5))) / ELLIPSE_AREA
        self.assertLess(abs(ratio - 1.0), 0.06)          # measured 1.0485
        arc = self.m.surface.getPoles()[1]
        radial = m.surface.getPoles()[1]
        for p, q in zip(arc, radial):       # the component along the arc position is held
            r = math.hypot(p.x, p.y)
            self.assertAlmostEqual((p.x * q.x + p.y * q.y) / r, r, places=9)
        self.assertGreater(max((p - q).Length for p, q in zip(arc, radial)), 1e-3)


class TestPolygons(unittest.TestCase):
    """Fig. 8: 7-vertex polygons (a 3 x 7 net for the linear blend), 11 sections each."""

    def check_simple(self, m):
        for t in np.linspace(0.0, 1.0, 11):
            section = m.section(t)
            self.assertEqual(crossings(section), 0, f"t = {t:g}")

    def test_linear_blend_of_two_different_arrows(self):
        b = transformed(ARROW, 90, 0.8, 1.3, 1.0, 0.5)
        m = morph(polygon(ARROW), polygon(b))
        self.assertEqual((m.surface.NbUPoles, m.surface.NbVPoles), (3, 7))
        self.check_simple(m)

    def test_helical_blend_of_a_turned_and_stretched_arrow(self):
        b = transformed(ARROW, 90, 0.8, 1.3, 1.0, 0.5)
        self.check_simple(morph(polygon(ARROW), polygon(b), **HELICAL))

    def test_helical_blend_of_a_turned_copy_keeps_area(self):
        b = transformed(ARROW, 150, 1.0, 1.0, 2.0, -1.0)
        m = morph(polygon(ARROW), polygon(b), **HELICAL)
        self.assertAlmostEqual(m.angles[0], 150.0, places=9)
        self.check_simple(m)
        area = polygon_area(np.array(ARROW, float))
        for t in (0.3, 0.5, 0.8):
            self.assertAlmostEqual(green_area(m.section(t)) / area, 1.0, places=9)

    def test_linear_blend_of_a_turned_copy_shrinks_as_a_spiral_similarity(self):
        # (1 - t) a + t (R a + d) = ((1 - t) I + t R) a + t d, and (1 - t) I + t R is a
        # rotation scaled by |1 - t + t e^(i theta)|: area factor (1-t)^2 + t^2 + 2t(1-t)cos.
        theta = math.radians(150.0)
        m = morph(polygon(ARROW), polygon(transformed(ARROW, 150, 1.0, 1.0, 2.0, -1.0)))
        area = polygon_area(np.array(ARROW, float))
        for t in (0.25, 0.5, 0.75):
            factor = (1 - t) ** 2 + t ** 2 + 2 * t * (1 - t) * math.cos(theta)
            self.assertAlmostEqual(green_area(m.section(t)) / area, factor, places=9)
        self.check_simple(m)

    def test_self_intersection_test_finds_a_figure_eight(self):
        eight = polygon([(0, 0), (2, 2), (2, 0), (0, 2)])
        square = [(0, 0), (2, 0), (2, 2), (0, 2)]
        m = morph(polygon(square), polygon(square))
        self.assertEqual(crossings(m.section(0.5)), 0)
        curve = Part.BSplineCurve()
        curve.buildFromPoles([v.Point for v in eight.OrderedVertexes], True, 1)
        self.assertEqual(crossings(curve.toShape()), 1)


if __name__ == "__main__":
    unittest.main()
