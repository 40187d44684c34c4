# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/sculpt_mesh.py: the sculpt mode's live tessellation and picking, against
OpenCASCADE's own evaluation of the same B-spline surfaces (an independent code)."""

import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.gui.sculpt_mesh import SurfaceGrid, intersect_ray, nearest_vertex


def rational_patch():
    """A bicubic 7 x 6 rational B-spline with uneven knots and weights 0.5 .. 2."""
    rng = np.random.default_rng(7)
    poles = [[FreeCAD.Vector(10.0 * i, 8.0 * j, float(rng.uniform(-3, 3))) for j in range(6)]
             for i in range(7)]
    weights = [[float(rng.uniform(0.5, 2.0)) for _ in range(6)] for _ in range(7)]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, [4, 1, 1, 1, 4], [4, 1, 1, 4],
                                     [0.0, 0.7, 1.5, 3.0, 4.0], [0.0, 1.0, 1.2, 3.0],
                                     False, False, 3, 3, weights)
    return surface


class TestSurfaceGrid(unittest.TestCase):

    def check_against_occt(self, part_surface):
        model = solver.Surface.from_part(part_surface)
        grid = SurfaceGrid(model, solver)
        points, normals = grid.points_and_normals(model.p)
        self.assertEqual(points.shape, (grid.u.size * grid.v.size, 3))
        for index in range(0, points.shape[0], 5):
            u, v = grid.parameters_of(index)
            expected = np.array(part_surface.value(u, v))
            np.testing.assert_allclose(points[index], expected, atol=1e-9)
            normal = np.array(part_surface.normal(u, v))
            self.assertAlmostEqual(abs(float(normal @ normals[index])), 1.0, places=9)
        return model, grid

    def test_rational_patch(self):
        model, grid = self.check_against_occt(rational_patch())
        # Every knot is a grid line (the spans' ends), so the mesh has no chord across one.
        for knot in (0.7, 1.5, 3.0):
            self.assertAlmostEqual(float(np.min(np.abs(grid.u - knot))), 0.0, places=12)

    def test_periodic_cylinder(self):
        face = Part.makeCylinder(10, 20).Faces[0].toNurbs().Faces[0]
        model, _ = self.check_against_occt(face.Surface)
        self.assertTrue(model.periodic_u)

    def test_new_coordinates_move_the_mesh(self):
        surface = rational_patch()
        model = solver.Surface.from_part(surface)
        grid = SurfaceGrid(model, solver)
        p = model.p.reshape(-1, 4)
        p[:, 2] += 5.0  # lift every control point: the surface moves by 5 in z
        points_before, _ = grid.points_and_normals(model.p)
        points_after, _ = grid.points_and_normals(p.ravel())
        np.testing.assert_allclose(points_after - points_before,
                                   np.tile([0.0, 0.0, 5.0], (points_before.shape[0], 1)),
                                   atol=1e-9)


class TestPicking(unittest.TestCase):

    def setUp(self):
        self.part = rational_patch()
        self.model = solver.Surface.from_part(self.part)
        self.grid = SurfaceGrid(self.model, solver)
        self.points, _ = self.grid.points_and_normals(self.model.p)

    def test_projection_finds_the_nearest_point(self):
        for u, v in ((0.3, 0.2), (1.9, 2.5), (3.6, 1.1)):
            on = np.array(self.part.value(u, v))
            off = on + 0.5 * np.array(self.part.normal(u, v))
            start = self.grid.parameters_of(nearest_vertex(self.points, off))
            pu, pv = self.model.project(off, start=start)
            self.assertAlmostEqual(pu, u, places=7)
            self.assertAlmostEqual(pv, v, places=7)

    def test_ray_meets_the_surface_under_the_cursor(self):
        direction = np.array([0.3, -0.4, -1.0])
        for u, v in ((0.5, 0.5), (2.2, 1.7), (3.8, 2.9)):
            on = np.array(self.part.value(u, v))
            picked = on + 0.8 * direction / np.linalg.norm(direction)  # off along the ray
            start = self.grid.parameters_of(nearest_vertex(self.points, picked))
            hit = intersect_ray(self.model, picked, direction, start)
            self.assertIsNotNone(hit)
            self.assertAlmostEqual(hit[0], u, places=7)
            self.assertAlmostEqual(hit[1], v, places=7)

    def test_a_ray_past_the_surface_gives_none(self):
        far = np.array([500.0, 500.0, 0.0])
        self.assertIsNone(intersect_ray(self.model, far, [0.0, 0.0, -1.0], (2.0, 1.5)))


if __name__ == "__main__":
    unittest.main()
