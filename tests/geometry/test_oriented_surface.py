# SPDX-License-Identifier: GPL-3.0-or-later
"""OrientedSurface's projection from a nearby start (Newton's method on the
distance) against OpenCASCADE's projection (GeomAPI_ProjectPointOnSurf) on
surfaces of revolution and extrusion, B-spline surfaces (rational or not,
periodic), offset surfaces; the fallback to OpenCASCADE where the start is no
good; bad input."""

import math
import unittest

import FreeCAD
import Part

from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface

V = FreeCAD.Vector


def _profile():
    curve = Part.BSplineCurve()
    curve.interpolate([V(5, 0, 0), V(6.5, 0, 3), V(5.5, 0, 6), V(7, 0, 9)])
    return curve


def _bumpy():
    """Non-rational bicubic 5 x 5 net over [0, 20]^2 with bumps."""
    surf = Part.BSplineSurface()
    rows = [[V(5 * i, 5 * j, 2.0 * math.sin(i + 0.7 * j)) for j in range(5)] for i in range(5)]
    surf.buildFromPolesMultsKnots(rows, [4, 1, 4], [4, 1, 4], [0, 0.5, 1], [0, 0.5, 1],
                                  False, False, 3, 3)
    return surf


def surfaces():
    """name -> (Part surface, (u0, u1, v0, v1) sampled)."""
    revolution = Part.SurfaceOfRevolution(_profile(), V(0, 0, 0), V(0, 0, 1))
    extrusion = Part.SurfaceOfExtrusion(_profile(), V(0.2, 1, 0.1))
    torus = Part.makeTorus(10, 3).Faces[0].toNurbs().Faces[0].Surface
    cylinder = Part.makeCylinder(5, 10).Faces[0].toNurbs().Faces[0].Surface
    v_end = revolution.bounds()[3]
    return {"revolution": (revolution, (0.0, 2 * math.pi, 0.1 * v_end, 0.9 * v_end)),
            "extrusion": (extrusion, (0.1 * v_end, 0.9 * v_end, -5.0, 5.0)),
            "bspline": (_bumpy(), (0.05, 0.95, 0.05, 0.95)),
            "rational_periodic": (torus, (0.0, 2 * math.pi, 0.0, 2 * math.pi)),
            "rational_cylinder": (cylinder, (0.0, 2 * math.pi, 1.0, 9.0)),
            "offset": (Part.OffsetSurface(_bumpy(), 1.5), (0.1, 0.9, 0.1, 0.9))}


class _Counted:
    """A Part surface whose ``parameter`` calls (OpenCASCADE's projection) are counted."""

    def __init__(self, surface):
        self._surface = surface
        self.projections = 0

    def parameter(self, point):
        self.projections += 1
        return self._surface.parameter(point)

    def __getattr__(self, name):
        return getattr(self._surface, name)


class _Face:
    def __init__(self, surface):
        self.Surface = surface
        self.Orientation = "Forward"


def _oriented(surface):
    oriented = OrientedSurface(_Face(surface))
    oriented.surface = _Counted(surface)
    return oriented


def _samples(bounds, count=5):
    u0, u1, v0, v1 = bounds
    for i in range(count):
        for j in range(count):
            yield (u0 + (u1 - u0) * (i + 0.37) / count, v0 + (v1 - v0) * (j + 0.61) / count)


def _off_surface(surface, u, v, height):
    """S(u, v) + height n: its foot point is S(u, v) while |height| is below the
    radii of curvature."""
    n = surface.normal(u, v)
    return surface.value(u, v) + n * height


class TestNewtonFoot(unittest.TestCase):

    def assert_same_foot(self, surface, x, found, label):
        """Newton's foot is OpenCASCADE's (in space: periodic u may differ by 2 pi)
        and at least as near to x; S - x is orthogonal to the surface."""
        u, v = surface.parameter(x)
        reference = surface.value(u, v)
        foot = surface.value(found[0], found[1])
        # OpenCASCADE's own projection converges to about 1e-9 in parameter
        self.assertLess(foot.distanceToPoint(reference), 1e-7, label)
        self.assertLessEqual(foot.distanceToPoint(x), reference.distanceToPoint(x) + 1e-12, label)
        r = foot - x
        for d in (surface.getDN(found[0], found[1], 1, 0), surface.getDN(found[0], found[1], 0, 1)):
            self.assertLess(abs(r.dot(d)) / d.Length, 1e-10 * max(1.0, x.Length), label)

    def test_near_start_no_projection(self):
        """From a start a little off the foot, Newton's answer is accepted and it is
        OpenCASCADE's foot point; the foot's derivatives come with it."""
        for name, (surface, bounds) in surfaces().items():
            if name == "offset":
                continue                # test_offset
            oriented = _oriented(surface)
            for height in (0.0, 0.4, -0.3):
                for u, v in _samples(bounds):
                    x = _off_surface(surface, u, v, height)
                    near = (u + 0.02 * (bounds[1] - bounds[0]), v - 0.015 * (bounds[3] - bounds[2]))
                    before = oriented.surface.projections
                    found = oriented.foot(x, near=near)
                    label = "%s h=%g at (%g, %g)" % (name, height, u, v)
                    self.assertEqual(oriented.surface.projections, before, label)
                    self.assert_same_foot(surface, x, found, label)
                    self.assertLess(found[2].distanceToPoint(surface.value(found[0], found[1])),
                                    1e-15, label)
                    self.assertLess((found[3] - surface.getDN(found[0], found[1], 1, 0)).Length,
                                    1e-15, label)
                    self.assertEqual(oriented.last_foot, found[:2])
                    self.assertEqual(oriented.parameter(x, near=near), found[:2])

    def test_box_edge(self):
        """Feet just inside the edge of a bounded surface's parameter box."""
        for name in ("bspline", "rational_cylinder", "extrusion"):
            surface = surfaces()[name][0]
            u0, u1, v0, v1 = surface.bounds()
            if name == "extrusion":
                v0, v1 = -5.0, 5.0
            oriented = _oriented(surface)
            for u, v in ((u0 + 1e-7, 0.5 * (v0 + v1)), (u1 - 1e-9, v1 - 1e-8),
                         (0.5 * (u0 + u1), v0 + 1e-10)):
                x = _off_surface(surface, u, v, 0.2)
                found = oriented.parameter(x, near=(u + 0.01 * (u1 - u0) * (1 if u < 0.5 * (u0 + u1) else -1), v))
                self.assertEqual(oriented.surface.projections, 0, name)
                self.assert_same_foot(surface, x, found, name)

    def test_revolution_turned_start(self):
        """On a surface of revolution a start at another angle (the previous sample
        of a rim) is turned to the point's azimuth first: accepted, the same foot."""
        surface, bounds = surfaces()["revolution"]
        oriented = _oriented(surface)
        for u, v in _samples(bounds):
            x = _off_surface(surface, u, v, 0.25)
            found = oriented.parameter(x, near=(u + 2.5, v + 0.1))
            self.assert_same_foot(surface, x, found, "(%g, %g)" % (u, v))
        self.assertEqual(oriented.surface.projections, 0)

    def test_far_start_falls_back(self):
        """A start on the far side of a closed surface (a maximum of the distance
        along u) or a foot well outside the parameter box: OpenCASCADE decides, and
        the answer is what the projection without a start gives."""
        surface, bounds = surfaces()["rational_cylinder"]
        oriented = _oriented(surface)
        x = _off_surface(surface, 1.0, 5.0, 0.5)
        found = oriented.parameter(x, near=(1.0 + math.pi, 5.0))
        self.assertEqual(oriented.surface.projections, 1)
        self.assertEqual(found, oriented.parameter(x))
        self.assert_same_foot(surface, x, found, "cylinder")

        # the exact far side of a circular extrusion: S - x is normal to the
        # surface there (a maximum of the distance along u), the first step is nil
        circle = Part.Circle(V(0, 0, 0), V(0, 0, 1), 5.0)
        surface = Part.SurfaceOfExtrusion(circle, V(0, 0, 1))
        oriented = _oriented(surface)
        x = surface.value(1.0, 2.0) + surface.normal(1.0, 2.0) * 0.5
        found = oriented.parameter(x, near=(1.0 + math.pi, 2.0))
        self.assertEqual(oriented.surface.projections, 1)
        self.assertAlmostEqual(found[0], 1.0, delta=1e-9)
        self.assert_same_foot(surface, x, found, "extruded circle")

        surface = surfaces()["bspline"][0]
        oriented = _oriented(surface)
        # far past the u = 1 edge: Newton walks out of the (grown) box
        x = surface.value(1.0, 0.5) + surface.getDN(1.0, 0.5, 1, 0) * 0.6
        found = oriented.parameter(x, near=(0.9, 0.5))
        self.assertEqual(oriented.surface.projections, 1)
        self.assertEqual(found, oriented.parameter(x))

    def test_offset(self):
        """An offset surface's getDN(u, v, 1, 0) is wrong (FreeCAD 0.20 / OCCT 7.6):
        no Newton there, the projection is what it was (Gauss-Newton from the
        start, OpenCASCADE's projection if that fails): the foot of a point on
        the surface is OpenCASCADE's."""
        surface, bounds = surfaces()["offset"]
        u, v, h = 0.17, 0.2, 1e-6
        su = surface.getDN(u, v, 1, 0)
        fd = (surface.value(u + h, v) - surface.value(u - h, v)) * (0.5 / h)
        self.assertGreater((su - fd).Length, 0.1)      # remove the exclusion once fixed
        oriented = _oriented(surface)
        for u, v in _samples(bounds, 3):
            x = surface.value(u, v)
            found = oriented.parameter(x, near=(u + 0.01, v - 0.01))
            self.assertLess(surface.value(*found).distanceToPoint(x), 1e-9)
            self.assertLess(surface.value(*found).distanceToPoint(
                surface.value(*surface.parameter(x))), 1e-9)

    def test_reach(self):
        """A foot farther than ``reach`` from the point is not taken from Newton."""
        surface, bounds = surfaces()["bspline"]
        oriented = _oriented(surface)
        x = _off_surface(surface, 0.4, 0.6, 1.0)
        near = (0.41, 0.59)
        self.assertIsNotNone(oriented.foot(x, near=near, reach=1.01))
        self.assertEqual(oriented.surface.projections, 0)
        found = oriented.foot(x, near=near, reach=0.5)
        self.assertEqual(oriented.surface.projections, 1)
        self.assert_same_foot(surface, x, found, "reach")

    def test_elementary_unchanged(self):
        """Planes and the other elementary surfaces keep OpenCASCADE's projection."""
        surface = Part.Plane(V(0, 0, 0), V(0, 0, 1))
        oriented = _oriented(surface)
        self.assertEqual(oriented.parameter(V(1, 2, 3), near=(1.0, 2.0)), surface.parameter(V(1, 2, 3)))
        self.assertEqual(oriented.surface.projections, 1)

    def test_bad_input(self):
        oriented = _oriented(_bumpy())
        with self.assertRaises((ValueError, TypeError, IndexError)):
            oriented.parameter((1.0, 2.0), near=(0.5, 0.5))
        with self.assertRaises(ValueError):
            oriented.parameter((1.0, "a", 3.0), near=(0.5, 0.5))


if __name__ == "__main__":
    unittest.main()
