# SPDX-License-Identifier: GPL-3.0-or-later
"""The corner balls of an apex (apex_balls.py): the triangulation of the faces' cycle
whose balls all fit, checked against the shrunk solid's vertices found directly."""

import itertools
import unittest

import numpy as np
import FreeCAD

from DNurbsWorkbench.geometry.apex_balls import ApexBalls, best_triangulation, diagonals
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from tests.geometry import corpus

V = FreeCAD.Vector


def _cycle(shape, apex):
    """The faces at ``apex`` in cycle order (consecutive faces share an edge)."""
    faces = [f for f in shape.Faces if any((v.Point - apex).Length < 1e-9 for v in f.Vertexes)]
    order = [faces.pop(0)]
    while faces:
        shared = [f for f in faces if any(e.isSame(g) for e in f.Edges for g in order[-1].Edges)]
        order.append(shared[0])
        faces.remove(shared[0])
    return order


def _planes(faces):
    out = []
    for f in faces:
        s = OrientedSurface(f)
        uv = s.parameter(np.array(tuple(f.CenterOfMass)))
        out.append((s.value(*uv), s.normal(*uv)))
    return out


class BestTriangulation(unittest.TestCase):
    def test_counts_and_minimax(self):
        for n in range(3, 9):
            triangles, worst = best_triangulation(n, lambda t: 0.0)
            self.assertEqual(len(triangles), n - 2)
            self.assertEqual(worst, 0.0)
        # a cost that only the fan from corner 2 avoids
        triangles, worst = best_triangulation(6, lambda t: 0.0 if 2 in t else 1.0)
        self.assertEqual(worst, 0.0)
        self.assertTrue(all(2 in t for t in triangles))


class ApexArrangement(unittest.TestCase):
    def check(self, shape, apex, radius, side=1.0):
        faces = _cycle(shape, apex)
        surfaces = [OrientedSurface(f) for f in faces]
        guesses = [s.parameter(np.array(tuple(apex))) for s in surfaces]
        corners = ApexBalls(surfaces, radius, side, guesses).arrangement()
        n = len(faces)
        self.assertEqual(len(corners), n - 2)
        planes = _planes(faces)
        # every vertex of the shrunk cone near the apex (three offset planes meeting
        # inside all others) is a corner ball's centre, and no other point is
        found = []
        for triple in itertools.combinations(range(n), 3):
            A = np.array([planes[k][1] for k in triple])
            b = np.array([planes[k][1].dot(planes[k][0]) - side * radius for k in triple])
            c = np.linalg.solve(A, b)
            if all(-side * (c - p).dot(nrm) >= radius - 1e-9 for p, nrm in planes):
                found.append(c)
        for corner in corners:
            self.assertLess(min(np.linalg.norm(corner.ball.centre - c) for c in found), 1e-9)
            for k, (p, nrm) in enumerate(planes):
                depth = -side * (corner.ball.centre - p).dot(nrm)
                self.assertGreater(depth, radius - 1e-9)
                if k in corner.faces:
                    self.assertAlmostEqual(depth, radius, delta=1e-9)
        return corners, diagonals(corners, n)

    def test_square_pyramid_one_ball(self):
        shape = corpus.pyramid(corpus.regular_polygon(4, 10.0), V(0, 0, 12))
        corners, diagonal = self.check(shape, V(0, 0, 12), 0.5)
        self.assertEqual(len(diagonal), 1)
        self.assertLess(np.linalg.norm(corners[0].ball.centre - corners[1].ball.centre), 1e-9)

    def test_offset_apexes(self):
        for base, apex in ((corpus.regular_polygon(4, 10.0), V(2, -1, 12)),
                           ([(-10, -5), (10, -5), (10, 5), (-10, 5)], V(0, 0, 12)),
                           (corpus.regular_polygon(5, 10.0), V(1.5, 0.8, 12)),
                           (corpus.regular_polygon(7, 30.0), V(3, 4, 25))):
            with self.subTest(faces=len(base)):
                corners, diagonal = self.check(corpus.pyramid(base, apex), apex, 1.0)
                self.assertEqual(len(diagonal), len(base) - 3)
                for c0, c1 in diagonal.values():
                    self.assertGreater(np.linalg.norm(corners[c0].ball.centre -
                                                      corners[c1].ball.centre), 1e-6)

    def test_pit_concave(self):
        pit = corpus.pyramid_pit()
        self.check(pit, V(1.5, -1, -9), 0.5, side=-1.0)


if __name__ == "__main__":
    unittest.main()
