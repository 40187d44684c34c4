# SPDX-License-Identifier: GPL-3.0-or-later
"""The corner ball touching three faces: a box corner's closed form, and the C++
path against the Python path (FreeCAD's evaluation) on the corners the vertex
corpus rounds."""

import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import corner_ball as cb
from DNurbsWorkbench.geometry import round_edges, vertex_plan
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from tests.geometry import corpus

V = FreeCAD.Vector


def _recorded_corners(names, nurbs=False):
    """(case name, surfaces, radius, side, guesses) of every corner ball that
    rounding the vertex cases ``names`` asks for; nurbs: of the cases' shapes
    converted to B-spline faces (the topology's numbering kept)."""
    calls = []

    def spy(surfaces, radius, side, guesses, *args, **kwargs):
        calls.append((case.name, surfaces, radius, side, [tuple(g) for g in guesses]))
        return cb.corner_ball(surfaces, radius, side, guesses, *args, **kwargs)

    cases = {c.name: c for c in corpus.vertex_cases()}
    saved = vertex_plan.corner_ball
    vertex_plan.corner_ball = spy
    try:
        for name in names:
            case = cases[name]
            shape = case.shape.toNurbs().Solids[0] if nurbs else case.shape
            round_edges(shape, case.edges, case.radius, "G1")
    finally:
        vertex_plan.corner_ball = saved
    return calls


def _guess(guesses):
    return np.array([c for uv in guesses for c in uv], dtype=float)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestCornerBall(unittest.TestCase):

    def test_box_corner(self):
        """A convex box corner: the ball's centre is r inside each face."""
        box = Part.makeBox(20, 20, 20)
        point = V(20, 20, 20)
        faces = [f for f in box.Faces if f.distToShape(Part.Vertex(point))[0] < 1e-9]
        surfaces = [OrientedSurface(f) for f in faces]
        guesses = [s.parameter(np.array([18.0, 18.0, 18.0])) for s in surfaces]
        ball = cb.corner_ball(surfaces, 3.0, 1.0, guesses)
        self.assertLess(np.abs(ball.centre - 17.0).max(), 1e-12)
        for p, n in zip(ball.points, ball.normals):
            self.assertLess(np.linalg.norm(ball.centre - (p - 3.0 * n)), 1e-12)

    def test_compiled_against_python(self):
        calls = _recorded_corners(("cube_corner", "pocket_all_edges", "quarter_cylinder_corner",
                                   "box_boss_all_edges"))
        kinds = set()
        for name, surfaces, radius, side, guesses in calls:
            self.assertTrue(all(s.analytic is not None for s in surfaces), name)
            kinds.add((name, side))
            ours = cb.corner_ball(surfaces, radius, side, guesses)
            ref = cb.corner_ball_python(surfaces, radius, side, _guess(guesses))
            self.assertLess(np.abs(ours.centre - ref.centre).max(), 1e-12, name)
            for field in ("points", "uvs", "normals"):
                for a, b in zip(getattr(ours, field), getattr(ref, field)):
                    self.assertEqual(a.shape, b.shape)
                    self.assertLess(np.abs(a - b).max(), 1e-12, "%s %s" % (name, field))
            self.assertEqual((ours.radius, ours.side), (ref.radius, ref.side))
        # convex and concave corners, one of them with a cylinder
        self.assertEqual({side for _, side in kinds}, {1.0, -1.0})
        self.assertIn("quarter_cylinder_corner", {name for name, _ in kinds})

    def test_compiled_against_python_on_bspline_faces(self):
        """Corners whose faces are B-spline surfaces (rational on the cylinder) go
        to the C++ solver too (OrientedSurface.native) and end where FreeCAD's
        evaluation does."""
        calls = _recorded_corners(("cube_corner", "quarter_cylinder_corner", "pocket_all_edges"),
                                  nurbs=True)
        core = solver._core()
        sides = set()
        for name, surfaces, radius, side, guesses in calls:
            self.assertTrue(all(isinstance(s.native, core.OrientedBSplineSurface)
                                for s in surfaces), name)
            sides.add(side)
            ours = cb.corner_ball(surfaces, radius, side, guesses)
            ref = cb.corner_ball_python(surfaces, radius, side, _guess(guesses))
            self.assertLess(np.abs(ours.centre - ref.centre).max(), 1e-12, name)
            for field in ("points", "uvs", "normals"):
                for a, b in zip(getattr(ours, field), getattr(ref, field)):
                    self.assertLess(np.abs(a - b).max(), 1e-12, "%s %s" % (name, field))
        self.assertEqual(sides, {1.0, -1.0})

    def test_failures_alike(self):
        """Out of iterations, or starting where a surface has no normal: the
        same exception from both paths."""
        name, surfaces, radius, side, guesses = _recorded_corners(("quarter_cylinder_corner",))[0]
        far = _guess(guesses) + 0.5
        messages = []
        for solve in (cb.corner_ball, cb.corner_ball_python):
            with self.assertRaises(ArithmeticError) as ctx:
                solve(surfaces, radius, side, far.reshape(3, 2) if solve is cb.corner_ball else far,
                      max_iter=1)
            messages.append(str(ctx.exception))
        self.assertIn("no ball of radius", messages[0])
        self.assertEqual(messages[0], messages[1])
        apex = Part.makeCone(0, 3, 4)
        faces = sorted(apex.Faces, key=lambda f: type(f.Surface).__name__)   # Cone, Plane
        surfaces = [OrientedSurface(faces[0]), OrientedSurface(faces[1]), OrientedSurface(faces[1])]
        start = np.array([1.0, 0.0, 0.5, 0.5, 0.2, 0.1])
        for solve in (cb.corner_ball, cb.corner_ball_python):
            with self.assertRaises(ArithmeticError) as ctx:
                solve(surfaces, 0.5, 1.0, start.reshape(3, 2) if solve is cb.corner_ball else start)
            self.assertEqual(str(ctx.exception), "degenerate surface point")

    def test_not_a_number(self):
        name, surfaces, radius, side, guesses = _recorded_corners(("cube_corner",))[0]
        bad = [list(g) for g in guesses]
        bad[1][0] = float("nan")
        with self.assertRaises(ValueError) as ctx:
            cb.corner_ball(surfaces, radius, side, bad)
        self.assertIn("guess", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
