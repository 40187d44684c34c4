# SPDX-License-Identifier: GPL-3.0-or-later
"""The corner patch's parts against independent references: the energy matrix
against the compiled solver's, the equilibrium against a dense null-space solve,
the corner ball against OpenCASCADE's distances, the Bernstein algebra against
pointwise arithmetic, and the collapsed corner's tangent plane."""

import math
import unittest

import numpy as np
import scipy.linalg as sla
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import bernstein, round_edges
from DNurbsWorkbench.geometry import corner_patch
from DNurbsWorkbench.geometry.corner_ball import corner_ball
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from DNurbsWorkbench.geometry.patch_energy import Basis1D, relax, relax_grid, stiffness
from tests.geometry import corpus

V = FreeCAD.Vector


class TestPatchEnergy(unittest.TestCase):
    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")

    def test_stiffness_is_the_solvers(self):
        ku = (0,) * 6 + (0.3, 0.6, 0.6) + (1,) * 6
        kv = (0,) * 4 + (0.5,) + (1,) * 4
        bu, bv = Basis1D(5, ku), Basis1D(3, kv)
        poles = np.random.default_rng(1).random((bu.count, bv.count, 3))
        model = solver.Surface(poles, np.ones((bu.count, bv.count)), list(ku), list(kv), 5, 3)
        material = solver.Material(mass=1, damping=1, tension=(0.3, 0.7), rigidity=(1.0, 2.5, 0.4))
        K_solver = solver.matrices(model, material, weights="frozen")[2].toarray()[0::4, 0::4]
        K = stiffness(bu, bv, (0.3, 0.7), (1.0, 2.5, 0.4))
        self.assertLess(np.abs(K - K_solver).max(), 1e-10 * np.abs(K).max())

    def test_relax_is_the_constrained_minimum(self):
        b = Basis1D(4, (0,) * 5 + (0.5,) + (1,) * 5)
        n = b.count
        K = stiffness(b, b, (0.1, 0.1), (1.0, 2.0, 1.0))
        rng = np.random.default_rng(3)
        start = rng.random((n * n, 3))
        fixed = np.zeros((n, n), dtype=bool)
        fixed[0, :] = fixed[-1, :] = fixed[:, 0] = fixed[:, -1] = True
        normal = np.array([0.3, -0.2, 0.9])
        normal /= np.linalg.norm(normal)
        planes = [(1 * n + j, normal, 0.25) for j in range(1, n - 1)]
        out = relax(K, start, fixed.ravel(), planes)
        self.assertLess(np.abs(out[fixed.ravel()] - start[fixed.ravel()]).max(), 1e-14)
        for index, nrm, offset in planes:
            self.assertAlmostEqual(float(nrm.dot(out[index])), offset, places=12)
        # independent: minimise over the null space of the constraints, densely
        free = np.flatnonzero(~fixed.ravel())
        H = np.kron(K[np.ix_(free, free)], np.eye(3))
        g = (K[np.ix_(free, np.flatnonzero(fixed.ravel()))] @ start[fixed.ravel()]).ravel()
        C = np.zeros((len(planes), 3 * free.size))
        d = np.zeros(len(planes))
        for r, (index, nrm, offset) in enumerate(planes):
            k = int(np.flatnonzero(free == index)[0])
            C[r, 3 * k:3 * k + 3] = nrm
            d[r] = offset
        x0 = np.linalg.lstsq(C, d, rcond=None)[0]
        Z = sla.null_space(C)
        y = np.linalg.solve(Z.T @ H @ Z, -Z.T @ (H @ x0 + g))
        direct = (x0 + Z @ y).reshape(-1, 3)
        self.assertLess(np.abs(direct - out[free]).max(), 1e-9)


    def test_grid_path_equals_the_dense_one(self):
        bu = Basis1D(5, (0,) * 6 + (0.4,) * 3 + (1,) * 6)
        bv = Basis1D(4, (0,) * 5 + (0.5,) + (1,) * 5)
        tension, rigidity = (0.2, 0.1), (1.0, 2.0, 0.5)
        K = stiffness(bu, bv, tension, rigidity)
        rng = np.random.default_rng(11)
        poles = rng.random((bu.count, bv.count, 3))
        fixed = np.zeros((bu.count, bv.count), dtype=bool)
        fixed[:2, :] = fixed[-2:, :] = fixed[:, :2] = fixed[:, -1:] = True
        normal = np.array([0.0, 0.6, 0.8])
        nv = bv.count
        planes = [(2 * nv + j, normal, 0.3) for j in range(2, nv - 1)]
        dense = relax(K, poles.reshape(-1, 3), fixed.ravel(), planes).reshape(poles.shape)
        grid = relax_grid(bu, bv, tension, rigidity, poles, fixed, planes)
        self.assertLess(np.abs(grid - dense).max(), 1e-10)


class TestBernstein(unittest.TestCase):
    def test_products_elevation_derivative(self):
        rng = np.random.default_rng(5)
        a, c = rng.random(4), rng.random((6, 3))
        x = np.linspace(0, 1, 11)
        prod = bernstein.multiply(a, c)
        self.assertLess(np.abs(bernstein.evaluate(prod, x) -
                               bernstein.evaluate(a, x)[:, None] * bernstein.evaluate(c, x)).max(),
                        1e-14)
        self.assertLess(np.abs(bernstein.evaluate(bernstein.elevate(c, 11), x) -
                               bernstein.evaluate(c, x)).max(), 1e-14)
        h = 1e-6
        fd = (bernstein.evaluate(c, x[1:-1] + h) - bernstein.evaluate(c, x[1:-1] - h)) / (2 * h)
        self.assertLess(np.abs(bernstein.evaluate(bernstein.derivative(c), x[1:-1]) - fd).max(),
                        1e-8)


class TestCornerBall(unittest.TestCase):
    def check(self, shape, vertex, radius, side):
        faces = [f for f in shape.Faces if any((v.Point - vertex).Length < 1e-9 for v in f.Vertexes)]
        self.assertEqual(len(faces), 3)
        surfaces = [OrientedSurface(f) for f in faces]
        guesses = [s.parameter(np.array(tuple(vertex))) for s in surfaces]
        ball = corner_ball(surfaces, radius, side, guesses)
        centre = V(*ball.centre)
        for f, p in zip(faces, ball.points):
            # OpenCASCADE's own distance from the centre to each face's surface
            self.assertAlmostEqual(Part.Vertex(centre).distToShape(f)[0], radius, places=9)
            self.assertAlmostEqual((V(*p) - centre).Length, radius, places=9)
        inside = shape.isInside(centre, 1e-9, True)
        self.assertEqual(inside, side > 0)
        return ball

    def test_box_corner(self):
        ball = self.check(Part.makeBox(20, 20, 20), V(20, 20, 20), 3.0, 1.0)
        self.assertLess(np.abs(ball.centre - 17.0).max(), 1e-10)

    def test_concave_pocket_corner(self):
        self.check(corpus.rectangular_pocket(), V(10, 12, 10), 2.0, -1.0)

    def test_corner_on_a_cylinder(self):
        self.check(Part.makeCylinder(20, 10, V(0, 0, 0), V(0, 0, 1), 90), V(20, 0, 10), 2.0, 1.0)


class TestCornerPatch(unittest.TestCase):
    """The patch of a cube corner, captured while rounding."""

    @classmethod
    def setUpClass(cls):
        if not solver.available():
            raise unittest.SkipTest("solver not built")
        cls.patches = {}
        original = corner_patch.CornerPatch.build

        def capture(patch):
            surface = original(patch)
            cls.patches[patch.continuity] = patch
            return surface
        box = Part.makeBox(20, 20, 20)
        names = corpus.at_vertex(box, V(20, 20, 20))
        corner_patch.CornerPatch.build = capture
        try:
            for continuity in ("G1", "G2"):
                round_edges(box, names, 3.0, continuity)
        finally:
            corner_patch.CornerPatch.build = original

    def test_degrees(self):
        self.assertEqual(self.patches["G1"].surface.UDegree, 7)
        self.assertEqual(self.patches["G2"].surface.UDegree, 11)

    def test_collapsed_corner_is_flat_on_its_face(self):
        for continuity, patch in self.patches.items():
            with self.subTest(continuity=continuity):
                poles = patch.poles
                self.assertLess(np.abs(poles[0] - patch.c_a).max(), 1e-12)
                # c_A is a contact of the corner ball with one of the box faces: the
                # rings next to it lie in that face's plane (its tangent plane, and for
                # G2 its zero curvature too)
                normal = patch.normal_a
                axis = int(np.argmax(np.abs(normal)))
                self.assertAlmostEqual(abs(normal[axis]), 1.0, places=12)
                self.assertAlmostEqual(patch.c_a[axis], 20.0, places=9)
                rings = 3 if continuity == "G2" else 2
                self.assertLess(np.abs(poles[:rings, :, axis] - 20.0).max(), 1e-9)
                s = patch.surface
                for v in np.linspace(0.1, 0.9, 5):
                    n = np.array(tuple(s.normal(1e-4, v)))
                    self.assertLess(math.degrees(math.acos(min(1.0, abs(n.dot(normal))))), 0.05)

    def test_rows_agree_where_sides_meet(self):
        for continuity, patch in self.patches.items():
            with self.subTest(continuity=continuity):
                self.assertLess(patch.mismatch, 1e-9)          # mm


if __name__ == "__main__":
    unittest.main()
