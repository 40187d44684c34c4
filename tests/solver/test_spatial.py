# SPDX-License-Identifier: GPL-3.0-or-later
"""solver_cpp spatial queries (kd-tree, closest points, collocation rows).

References share no code with the compiled path: brute-force nearest
neighbours in numpy; OpenCASCADE's distToShape on the exact Part face for
closest points (inside the patch and beyond its edges); the solver model's
own evaluation and derivatives for feet, tangents and collocation rows.
"""

import unittest

import FreeCAD
import numpy as np
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import _fit_spatial as spatial
from tests.solver.models import wavy_surface


def core():
    return solver._core()


def curved_patch():
    """A non-rational bicubic patch over [0, 1]² bent in two directions (z up to ~0.4)."""
    n, p = 7, 3
    k = np.r_[[0.0] * p, np.linspace(0, 1, n - p + 1), [1.0] * p]
    g = np.linspace(0, 1, n)
    P = np.zeros((n, n, 3))
    P[..., 0], P[..., 1] = g[:, None], g[None, :]
    P[..., 2] = 0.4 * np.sin(3 * P[..., 0]) * np.cos(2 * P[..., 1])
    return solver.Surface(P, np.ones((n, n)), k, k, p, p)


class PointTreeTest(unittest.TestCase):
    def test_nearest_matches_brute_force(self):
        rng = np.random.default_rng(3)
        pts = rng.normal(size=(2000, 3))
        queries = rng.normal(size=(500, 3)) * 1.5
        tree = core().PointTree(pts)
        self.assertEqual(tree.size, 2000)
        for threads in (1, 2):
            idx, d2 = tree.nearest(queries, threads)
            ref = ((queries[:, None, :] - pts[None, :, :]) ** 2).sum(axis=2)
            np.testing.assert_array_equal(idx, ref.argmin(axis=1))
            np.testing.assert_allclose(d2, ref.min(axis=1), rtol=1e-12, atol=1e-14)

    def test_bad_input_is_a_value_error(self):
        with self.assertRaises(ValueError):
            core().PointTree(np.zeros((0, 3)))
        tree = core().PointTree(np.zeros((3, 3)))
        with self.assertRaises(ValueError):
            tree.nearest(np.array([[0.0, np.nan, 0.0]]))


class ClosestPointsTest(unittest.TestCase):
    def setUp(self):
        self.model = curved_patch()
        self.face = Part.Face(self.model.to_part())
        rng = np.random.default_rng(11)
        # Points above and below the patch, some well beyond its edges.
        self.points = np.column_stack([rng.uniform(-0.3, 1.3, 400), rng.uniform(-0.3, 1.3, 400),
                                       rng.uniform(-0.5, 0.8, 400)])

    def occt_distance(self, p):
        return Part.Vertex(FreeCAD.Vector(*map(float, p))).distToShape(self.face)[0]

    def test_distances_match_opencascade(self):
        for threads in (1, 2):
            r = spatial.closest_points(self.model, self.points, threads=threads)
            ref = np.array([self.occt_distance(p) for p in self.points])
            np.testing.assert_allclose(r["distance"], ref, atol=1e-7)
            self.assertEqual(r["not_converged"], 0)

    def test_feet_tangents_and_rows_agree_with_the_model(self):
        r = spatial.closest_points(self.model, self.points[:60])
        P = self.model.poles.reshape(-1, 3)
        for i in range(60):
            u, v = r["params"][i]
            d = self.model.derivatives(u, v, order=1)
            np.testing.assert_allclose(r["foot"][i], d[0], atol=1e-13)
            np.testing.assert_allclose(r["du"][i], d[1], atol=1e-12)
            np.testing.assert_allclose(r["dv"][i], d[2], atol=1e-12)
            np.testing.assert_allclose(r["R"][i] @ P[r["cp"][i]], d[0], atol=1e-12)
            self.assertAlmostEqual(r["R"][i].sum(), 1.0, places=13)
            self.assertAlmostEqual(np.linalg.norm(d[0] - self.points[i]), r["distance"][i], places=12)

    def test_nearest_point_is_a_stationary_point(self):
        # Inside the domain the residual is normal to the surface; on an edge,
        # normal to that edge's tangent; bound flags say which.
        r = spatial.closest_points(self.model, self.points)
        res = self.points - r["foot"]
        for i in range(len(res)):
            flags = r["bound"][i]
            u, v = r["params"][i]
            self.assertEqual(bool(flags & 1), u in (0.0, 1.0))
            self.assertEqual(bool(flags & 2), v in (0.0, 1.0))
            scale = np.linalg.norm(res[i]) + 1e-12
            if not flags & 1:
                self.assertLess(abs(res[i] @ r["du"][i]) / np.linalg.norm(r["du"][i]), 1e-8 * max(scale, 1))
            if not flags & 2:
                self.assertLess(abs(res[i] @ r["dv"][i]) / np.linalg.norm(r["dv"][i]), 1e-8 * max(scale, 1))

    def test_previous_parameters_do_not_change_the_answer(self):
        first = spatial.closest_points(self.model, self.points)
        rng = np.random.default_rng(5)
        wrong = rng.uniform(0, 1, (len(self.points), 2))
        again = spatial.closest_points(self.model, self.points, previous=wrong)
        np.testing.assert_allclose(again["distance"], first["distance"], atol=1e-9)

    def test_rational_surface(self):
        model = wavy_surface()
        face = Part.Face(model.to_part())
        rng = np.random.default_rng(2)
        bb = face.BoundBox
        pts = np.column_stack([rng.uniform(bb.XMin, bb.XMax, 100), rng.uniform(bb.YMin, bb.YMax, 100),
                               rng.uniform(bb.ZMin - 1, bb.ZMax + 1, 100)])
        r = spatial.closest_points(model, pts)
        ref = np.array([Part.Vertex(FreeCAD.Vector(*map(float, p))).distToShape(face)[0] for p in pts])
        np.testing.assert_allclose(r["distance"], ref, atol=1e-7 * max(1.0, bb.DiagonalLength))

    def test_project_from_start_with_zero_iterations_evaluates_there(self):
        start = np.array([[0.25, 0.75], [1.0, 0.0]])
        r = spatial.project_from(self.model, self.points[:2], start, iterations=0)
        np.testing.assert_array_equal(r["params"], start)
        np.testing.assert_allclose(r["foot"][0], self.model.evaluate(0.25, 0.75), atol=1e-14)
        self.assertEqual(r["bound"][1], 3)

    def test_bad_input_is_a_value_error(self):
        with self.assertRaises(ValueError):
            spatial.closest_points(self.model, np.array([[0.0, np.nan, 0.0]]))
        with self.assertRaises(ValueError):
            spatial.surface_points(self.model, np.array([[1.5, 0.5]]))
        with self.assertRaises(ValueError):
            spatial.closest_points(self.model, self.points[:3], previous=np.zeros((2, 2)))


class CollocationTest(unittest.TestCase):
    def test_rows_reproduce_points_of_a_rational_surface(self):
        model = wavy_surface()
        rng = np.random.default_rng(8)
        (u0, u1), (v0, v1) = model.domain(0), model.domain(1)
        params = np.column_stack([rng.uniform(u0, u1, 50), rng.uniform(v0, v1, 50)])
        pts, B = spatial.collocation(model, params)
        self.assertEqual(B.shape, (50, model.ncp))
        np.testing.assert_allclose(B @ model.poles.reshape(-1, 3), pts, atol=1e-12)
        for i, (u, v) in enumerate(params):
            np.testing.assert_allclose(pts[i], model.evaluate(u, v), atol=1e-12)
            # the position columns of the Jacobian are the rational basis values
            J = model.jacobian(u, v)
            np.testing.assert_allclose(B[i].toarray().ravel(), J[0, 0::4], atol=1e-13)


class CellSumsTest(unittest.TestCase):
    """cell_sums against per-point sums in numpy, grouped by hand."""

    def test_sums_per_cell_match_the_points(self):
        model = curved_patch()
        rng = np.random.default_rng(5)
        params = rng.uniform(0, 1, (300, 2))
        _, cp, R = core().surface_points(model._m, params)
        n, nloc = cp.shape
        a, b = rng.uniform(0.01, 1, n), rng.uniform(-1, 1, n)
        v, Qy = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
        cells, blocks, rhs = spatial.cell_sums(cp, R, a, b, v, Qy, model.ncp)
        self.assertEqual(len(np.unique(cp[:, 0])), len(cells))
        for c in range(len(cells)):
            mine = np.flatnonzero(cp[:, 0] == cells[c, 0])
            self.assertTrue(np.all(cp[mine] == cells[c]))  # a cell's points share their control points
            Q = a[mine, None, None] * np.eye(3) + b[mine, None, None] * v[mine, :, None] * v[mine, None, :]
            ref = np.einsum("ia,ib,ixz->axbz", R[mine], R[mine], Q).reshape(3 * nloc, 3 * nloc)
            np.testing.assert_allclose(blocks[c], ref, atol=1e-12)
            np.testing.assert_allclose(rhs[c], np.einsum("ia,ix->ax", R[mine], Qy[mine]).ravel(), atol=1e-12)

    def test_bad_input_is_a_value_error(self):
        cp = np.zeros((2, 4), dtype=np.int32)
        R = np.ones((2, 4))
        one, vec = np.ones(2), np.ones((2, 3))
        with self.assertRaisesRegex(ValueError, "out of range"):
            spatial.cell_sums(cp + 7, R, one, one, vec, vec, 5)
        with self.assertRaisesRegex(ValueError, "shape"):
            spatial.cell_sums(cp, np.ones((2, 3)), one, one, vec, vec, 5)
        with self.assertRaisesRegex(ValueError, "one a, b"):
            spatial.cell_sums(cp, R, np.ones(3), one, vec, vec, 5)


if __name__ == "__main__":
    unittest.main()
