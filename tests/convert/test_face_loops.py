# SPDX-License-Identifier: GPL-3.0-or-later
"""Trimmed faces: the loops returned with a face, mapped into the NURBS
parameter space, must trace the face's edges on the NURBS surface."""

import math
import unittest

import numpy as np

import Part

from .checks import TOL, V, conic_parameter, size_of, xyz
from .support import convert
from . import reference_nurbs as ref


def distance_to_edge(edge, point):
    """Analytic distance from a point to a line-segment or circle(-arc) edge."""
    curve = edge.Curve
    if isinstance(curve, (Part.Line, Part.LineSegment)):
        a, b = xyz(edge.Vertexes[0].Point), xyz(edge.Vertexes[-1].Point)
        t = np.clip((point - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        return float(np.linalg.norm(a + t * (b - a) - point))
    if isinstance(curve, Part.Circle):
        d = point - xyz(curve.Center)
        axis = xyz(curve.Axis)
        h = d @ axis
        rho = np.linalg.norm(d - h * axis)
        angle = conic_parameter(curve, point) % (2 * math.pi)
        inside = edge.ParameterRange[0] - 1e-9 <= angle <= edge.ParameterRange[1] + 1e-9 or \
            edge.ParameterRange[0] - 1e-9 <= angle + 2 * math.pi <= edge.ParameterRange[1] + 1e-9
        return float(math.hypot(rho - curve.Radius, h)) if inside else math.inf
    raise AssertionError(f"test helper has no distance for {type(curve).__name__}")


def boundary_distance(face, point):
    edges = [e for e in face.Edges if not e.Degenerated]
    near = min(distance_to_edge(e, point) for e in edges)
    degenerate = [xyz(e.Vertexes[0].Point) for e in face.Edges if e.Degenerated]
    return min([near] + [float(np.linalg.norm(point - p)) for p in degenerate])


def signed_area(loop, count=40):
    points = []
    for segment in loop:
        lo, hi = ref.domain(segment["knots"], segment["degree"], segment["periodic"])
        points += [ref.curve_point(segment, t) for t in np.linspace(lo, hi, count)]
    x, y = np.array(points).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _cylinder_with_window():
    cylinder = Part.makeCylinder(2, 4)
    return [f for f in cylinder.cut(Part.makeBox(1.8, 6, 1, V(-3, -3, 1.5))).Faces
            if isinstance(f.Surface, Part.Cylinder)][0]


def _plane_with_hole():
    block = Part.makeBox(4, 4, 1).cut(Part.makeCylinder(1, 3, V(2, 2, -1)))
    return [f for f in block.Faces if isinstance(f.Surface, Part.Plane) and len(f.Wires) == 2][0]


def _sphere_cap():
    cut = Part.makeSphere(2).common(Part.makeBox(6, 6, 3, V(-3, -3, 0.7)))
    return [f for f in cut.Faces if isinstance(f.Surface, Part.Sphere)][0]


def _torus_quarter():
    return [f for f in Part.makeTorus(4, 1).common(Part.makeBox(6, 6, 3, V(0, 0, -1.5))).Faces
            if isinstance(f.Surface, Part.Toroid)][0]


FACES = [
    ("box face", lambda: Part.makeBox(1, 2, 3).Face2, False),
    ("plane with a round hole", _plane_with_hole, True),
    ("full cylinder", lambda: Part.makeCylinder(1, 2).Faces[0], False),
    ("cylinder with a window", _cylinder_with_window, True),
    ("full sphere", lambda: Part.makeSphere(1.5).Faces[0], False),
    ("sphere cap", _sphere_cap, False),
    ("torus quarter", _torus_quarter, False),
    ("cone", lambda: Part.makeCone(2, 1, 3).Faces[0], False),
]


class TestFaceLoops(unittest.TestCase):

    def test_loops_trace_the_face_boundary(self):
        for name, make, trimmed in FACES:
            with self.subTest(name):
                face = make()
                arrays = convert.surface_arrays(face)
                self.assertEqual(arrays["trimmed"], trimmed)
                self.assertEqual(len(arrays["loops"]), len(face.Wires))
                size = size_of(arrays["poles"])
                for loop in arrays["loops"]:
                    for segment in loop:
                        self.assertEqual(segment["poles"].shape[1], 2)
                        lo, hi = ref.domain(segment["knots"], segment["degree"], False)
                        for t in np.linspace(lo, hi, 15):
                            point = ref.surface_point(arrays, *ref.curve_point(segment, t))
                            self.assertLess(boundary_distance(face, point), TOL * size)

    def test_loops_are_closed_and_oriented(self):
        for name, make, _ in FACES:
            with self.subTest(name):
                arrays = convert.surface_arrays(make())
                for index, loop in enumerate(arrays["loops"]):
                    ends = []
                    for segment in loop:
                        lo, hi = ref.domain(segment["knots"], segment["degree"], False)
                        ends.append((ref.curve_point(segment, lo), ref.curve_point(segment, hi)))
                    for (_, end), (start, _) in zip(ends, ends[1:] + ends[:1]):
                        self.assertLess(np.linalg.norm(end - start), 1e-9)
                    area = signed_area(loop)
                    self.assertGreater(area, 0.0) if index == 0 else self.assertLess(area, 0.0)

    def test_every_vertex_is_a_loop_corner(self):
        face = _cylinder_with_window()
        arrays = convert.surface_arrays(face)
        corners = [ref.surface_point(arrays, *ref.curve_point(s, ref.domain(s["knots"], s["degree"], False)[0]))
                   for loop in arrays["loops"] for s in loop]
        for vertex in face.Vertexes:
            self.assertLess(min(np.linalg.norm(xyz(vertex.Point) - c) for c in corners), TOL * 4)

    def test_bspline_face_loops_are_its_pcurves(self):
        # On a B-spline surface nothing is re-parametrised: every loop segment
        # is one of the face's pcurves, point for point (reversed or not).
        surface = Part.BSplineSurface()
        surface.interpolate([[V(i, j, 0.3 * math.sin(i + 0.7 * j)) for j in range(5)] for i in range(5)])
        face = surface.toShape().cut(Part.makeCylinder(0.8, 4, V(2, 2, -2))).Faces[0]
        arrays = convert.surface_arrays(face)
        self.assertTrue(arrays["trimmed"])
        self.assertEqual([len(loop) for loop in arrays["loops"]], [4, len(face.Wires[1].Edges)])
        pcurves = [face.curveOnSurface(e) for e in face.Edges]
        for segment in (s for loop in arrays["loops"] for s in loop):
            lo, hi = ref.domain(segment["knots"], segment["degree"], False)
            ts = np.linspace(lo, hi, 9)
            points = [ref.curve_point(segment, t) for t in ts]

            def matches(pcurve, flip):
                c, a, b = pcurve
                if max(abs(a - lo), abs(b - hi)) > 1e-12:
                    return False
                return all(np.linalg.norm(p - [c.value(a + b - t if flip else t).x,
                                               c.value(a + b - t if flip else t).y]) < TOL * 5
                           for p, t in zip(points, ts))
            self.assertTrue(any(matches(pc, flip) for pc in pcurves for flip in (False, True)))

    def test_plane_hole_loop_is_the_exact_circle(self):
        face = _plane_with_hole()
        hole = convert.surface_arrays(face)["loops"][1]
        self.assertEqual(len(hole), 1)
        self.assertEqual(hole[0]["degree"], 2)  # rational quadratic, not an approximation

    def test_non_isoparametric_trim_on_a_cylinder_is_refused(self):
        drilled = Part.makeCylinder(2, 6).cut(Part.makeCylinder(0.5, 6, V(-3, 0, 3), V(1, 0, 0)))
        face = [f for f in drilled.Faces if isinstance(f.Surface, Part.Cylinder)
                and abs(f.Surface.Radius - 2) < 1e-9][0]
        with self.assertRaisesRegex(ValueError, "loops=False"):
            convert.surface_arrays(face)
        arrays = convert.surface_arrays(face, loops=False)
        self.assertNotIn("loops", arrays)
        self.assertTrue(arrays["periodic_u"])


if __name__ == "__main__":
    unittest.main()
