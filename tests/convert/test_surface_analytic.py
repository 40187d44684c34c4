# SPDX-License-Identifier: GPL-3.0-or-later
"""Planes, cylinders, cones, spheres, tori, surfaces of revolution and of
extrusion through exact NURBS.

Straight directions keep their parameter; circular ones get the rational
tan(t/2) parameter. So every reference point must lie on the original
surface, at original parameters equal to the NURBS ones along straight
directions, increasing with them along circular ones, and equal to them at
the knots (span ends)."""

import math
import unittest

import numpy as np

import FreeCAD
import Part

from .checks import TOL, V, conic_parameter, size_of, unwrap_near, xyz
from .support import convert
from . import reference_nurbs as ref


def _elementary_faces():
    placed_box = Part.makeBox(2, 3, 4)
    placed_box.Placement = FreeCAD.Placement(V(1, 2, 3), FreeCAD.Rotation(V(1, 2, 0), 35))
    partial = Part.makeCylinder(1.5, 3, V(0, 0, 0), V(0, 0, 1), 120)
    return [
        ("plane (box face, placed)", placed_box.Face1, ("identity", "identity")),
        ("plane rectangle", Part.makePlane(3, 2, V(1, 1, 1), V(1, 0, 1)), ("identity", "identity")),
        ("full cylinder", Part.makeCylinder(2, 5, V(1, 0, 0), V(0, 1, 1)).Faces[0], ("circular", "identity")),
        ("partial cylinder", partial.Faces[0], ("circular", "identity")),
        ("cone", Part.makeCone(2, 0.5, 3, V(0, 0, 1), V(1, 0, 0)).Faces[0], ("circular", "identity")),
        ("sphere", Part.makeSphere(2.5, V(1, 1, 1)).Faces[0], ("circular", "circular")),
        ("sphere zone", Part.makeSphere(2, V(0, 0, 0), V(0, 0, 1), -30, 60, 200).Faces[0],
         ("circular", "circular")),
        ("torus", Part.makeTorus(4, 1.2, V(0, 0, 0), V(0, 1, 0)).Faces[0], ("circular", "circular")),
    ]


def _params(arrays, name, count=7):
    return ref.sample_parameters(arrays["knots_" + name], arrays["degree_" + name],
                                 arrays["periodic_" + name], count=count, beyond=False)


class TestElementarySurfaces(unittest.TestCase):

    def test_points_lie_on_the_surface_at_matching_parameters(self):
        for name, face, kinds in _elementary_faces():
            with self.subTest(name):
                surface = face.Surface
                arrays = convert.surface_arrays(face, loops=False)
                size = size_of(arrays["poles"])
                for s in _params(arrays, "u"):
                    for r in _params(arrays, "v"):
                        point = ref.surface_point(arrays, s, r)
                        u, v = surface.parameter(V(*point))
                        self.assertLess(np.linalg.norm(xyz(surface.value(u, v)) - point), TOL * size)
                        if kinds[0] == "identity":
                            self.assertAlmostEqual(u, s, delta=TOL * size)
                        if kinds[1] == "identity":
                            self.assertAlmostEqual(v, r, delta=TOL * size)
                self._check_circular_directions(surface, arrays, kinds)

    def _check_circular_directions(self, surface, arrays, kinds):
        # Along a circular direction: original parameter increases with the
        # NURBS one and equals it at the knots.
        for k, name in enumerate("uv"):
            if kinds[k] != "circular":
                continue
            lo, hi = ref.domain(arrays["knots_" + name], arrays["degree_" + name],
                                arrays["periodic_" + name])
            other = "vu"[k]
            olo, ohi = ref.domain(arrays["knots_" + other], arrays["degree_" + other],
                                  arrays["periodic_" + other])
            fixed = olo + 0.37 * (ohi - olo)
            previous = -math.inf
            for s in list(np.linspace(lo, hi, 40)) + sorted(set(arrays["knots_" + name])):
                uv = (s, fixed) if k == 0 else (fixed, s)
                t = surface.parameter(V(*ref.surface_point(arrays, *uv)))[k]
                t = unwrap_near(t, s)
                if s in arrays["knots_" + name]:
                    self.assertAlmostEqual(t, s, delta=1e-12 * max(1.0, abs(s)))
                elif s >= previous:
                    self.assertGreater(t, previous - 1e-12)
                previous = t

    def test_full_turns_are_periodic(self):
        cylinder = convert.surface_arrays(Part.makeCylinder(2, 5).Faces[0])
        self.assertEqual((cylinder["periodic_u"], cylinder["periodic_v"]), (True, False))
        torus = convert.surface_arrays(Part.makeTorus(4, 1).Faces[0])
        self.assertEqual((torus["periodic_u"], torus["periodic_v"]), (True, True))
        partial = convert.surface_arrays(Part.makeCylinder(1, 1, V(0, 0, 0), V(0, 0, 1), 90).Faces[0])
        self.assertFalse(partial["periodic_u"])

    def test_periodic_seam_is_continuous(self):
        arrays = convert.surface_arrays(Part.makeTorus(4, 1.2).Faces[0])
        two_pi = 2 * math.pi
        for u, v in ((two_pi + 0.3, 1.0), (-0.2, two_pi + 0.5), (two_pi - 1e-13, 1e-13)):
            np.testing.assert_allclose(ref.surface_point(arrays, u, v),
                                       ref.surface_point(arrays, u % two_pi, v % two_pi),
                                       rtol=0, atol=TOL * 5)

    def test_bare_surfaces(self):
        sphere = convert.surface_arrays(Part.Sphere())
        self.assertTrue(sphere["periodic_u"])
        with self.assertRaisesRegex(ValueError, "unbounded"):
            convert.surface_arrays(Part.Cylinder())
        bounded = convert.surface_arrays(Part.Cylinder(), bounds=(0.0, 1.0, -2.0, 2.0))
        self.assertEqual(ref.domain(bounded["knots_v"], 1, False), (-2.0, 2.0))

    def test_bounds_beyond_one_turn_keep_their_parameters(self):
        # BRepBuilderAPI_MakeFace folds periodic ranges into [0, 2 pi); the
        # arrays must still be labelled by the requested bounds.
        for surface, bounds in ((Part.Cylinder(), (6.5, 8.0, -0.5, 0.5)),
                                (Part.Toroid(), (-5.0, -3.0, 7.0, 9.0)),
                                (Part.Sphere(), (2 * math.pi - 1e-14, 2.5 * math.pi, -0.5, 0.5))):
            with self.subTest(type(surface).__name__):
                arrays = convert.surface_arrays(surface, bounds=bounds)
                self.assertEqual(ref.domain(arrays["knots_u"], arrays["degree_u"], False), bounds[:2])
                self.assertEqual(ref.domain(arrays["knots_v"], arrays["degree_v"], False), bounds[2:])
                for k in sorted(set(arrays["knots_u"])):
                    point = ref.surface_point(arrays, k, 0.5 * (bounds[2] + bounds[3]))
                    u, _ = surface.parameter(V(*point))
                    self.assertAlmostEqual(unwrap_near(u, k), k, delta=1e-12 * max(1.0, abs(k)))

    def test_round_trip(self):
        for name, face, _ in _elementary_faces():
            with self.subTest(name):
                arrays = convert.surface_arrays(face, loops=False)
                again = convert.surface_arrays(convert.make_bspline_surface(**arrays))
                for key in ("poles", "weights", "knots_u", "knots_v", "periodic_u", "periodic_v"):
                    np.testing.assert_array_equal(again[key], arrays[key])


def _meridian(point, origin, axis):
    """(distance from the axis, height along it) of a point."""
    d = point - origin
    h = d @ axis
    return float(np.linalg.norm(d - h * axis)), float(h)


class TestRevolutionAndExtrusion(unittest.TestCase):

    def test_revolution_of_bspline_profile(self):
        profile = Part.BSplineCurve()
        profile.buildFromPolesMultsKnots([V(1, 0, 0), V(2, 0, 1), V(1.5, 0, 2), V(2.5, 0, 3)],
                                         [4, 4], [0, 1], False, 3, [1, 0.6, 1.4, 1])
        face = Part.Edge(profile).revolve(V(0, 0, 0), V(0, 0, 1), 360).Faces[0]
        surface = face.Surface
        self.assertIsInstance(surface, Part.SurfaceOfRevolution)
        arrays = convert.surface_arrays(face, loops=False)
        axis = xyz(surface.Direction)
        for s in _params(arrays, "u"):
            for v in _params(arrays, "v"):
                point = ref.surface_point(arrays, s, v)
                on_profile = xyz(profile.value(v))
                # Same meridian coordinates as the profile at the same v...
                np.testing.assert_allclose(_meridian(point, xyz(surface.Location), axis),
                                           _meridian(on_profile, xyz(surface.Location), axis),
                                           rtol=0, atol=TOL * 3)
                # ...and FreeCAD's own value at the rotation angle of the point.
                angle = math.atan2(np.cross(on_profile * [1, 1, 0], point * [1, 1, 0]) @ axis,
                                   (on_profile * [1, 1, 0]) @ (point * [1, 1, 0]))
                np.testing.assert_allclose(point, xyz(surface.value(angle % (2 * math.pi), v)),
                                           rtol=0, atol=TOL * 3)

    def test_revolution_of_circle_arc_and_of_hyperbola(self):
        arc = Part.Edge(Part.Circle(V(3, 0, 0), V(0, 1, 0), 1.0), 0.0, 2.5)
        hyperbola = Part.Edge(Part.Hyperbola(V(0, 0, 0), 1.5, 0.8), -1.0, 1.3)
        for name, edge, axis, on_profile in (
                ("circle arc about z", arc, V(0, 0, 1),
                 lambda rho, h: math.hypot(rho - 3.0, h) - 1.0),
                ("hyperbola about y", hyperbola, V(0, 1, 0),
                 lambda rho, h: (rho / 1.5) ** 2 - (h / 0.8) ** 2 - 1.0)):
            with self.subTest(name):
                face = edge.revolve(V(0, 0, 0), axis, 300).Faces[0]
                arrays = convert.surface_arrays(face, loops=False)
                for s in _params(arrays, "u"):
                    for r in _params(arrays, "v"):
                        rho, h = _meridian(ref.surface_point(arrays, s, r), np.zeros(3), xyz(axis))
                        self.assertAlmostEqual(on_profile(rho, h), 0.0, delta=TOL * 10)

    def test_extrusion_of_bspline_keeps_both_parameters(self):
        curve = Part.BSplineCurve()
        curve.buildFromPolesMultsKnots([V(0, 0, 0), V(1, 2, 0), V(3, 1, 0), V(4, 3, 1), V(5, 0, 0)],
                                       [4, 1, 4], [0, 0.4, 1], False, 3, [1, 2, 0.5, 1, 1])
        face = Part.Edge(curve).extrude(V(0.2, 0.3, 2.0)).Faces[0]
        surface = face.Surface
        self.assertIsInstance(surface, Part.SurfaceOfExtrusion)
        arrays = convert.surface_arrays(face)
        for u in _params(arrays, "u"):
            for v in _params(arrays, "v"):
                np.testing.assert_allclose(ref.surface_point(arrays, u, v), xyz(surface.value(u, v)),
                                           rtol=0, atol=TOL * 6)

    def test_extrusion_of_ellipse_arc(self):
        ellipse = Part.Ellipse(V(0, 0, 0), 3.0, 1.0)
        face = Part.Edge(ellipse, 0.5, 4.0).extrude(V(0, 0, 2)).Faces[0]
        surface = face.Surface
        self.assertIsInstance(surface, Part.SurfaceOfExtrusion)
        arrays = convert.surface_arrays(face)
        direction = xyz(surface.Direction)
        for s in _params(arrays, "u"):
            for v in _params(arrays, "v"):
                q = ref.surface_point(arrays, s, v) - v * direction
                t = unwrap_near(conic_parameter(ellipse, q), s)
                np.testing.assert_allclose(q, xyz(ellipse.value(t)), rtol=0, atol=TOL * 3)


if __name__ == "__main__":
    unittest.main()
