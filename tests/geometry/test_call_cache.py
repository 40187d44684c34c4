# SPDX-License-Identifier: GPL-3.0-or-later
"""The per-call cache of face descriptions (call_cache.py) and the lookups built on
it: what is shared within one round_edges call, what is not, and that a rounding
gives bit for bit the same solid with the cache as without it."""

import contextlib
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import analytic_surface, call_cache, end_trim, round_edges
from DNurbsWorkbench.geometry.spline_interp import interpolate, interpolation_basis
from DNurbsWorkbench.geometry.topology import ancestors, distinct, element_index, index_in
from tests.geometry import corpus

V = FreeCAD.Vector


def _counting():
    made = []

    def make(face):
        made.append(face)
        return len(made)
    return made, make


def _fingerprint(solid):
    """Every B-spline face's poles and knots, and the volume."""
    out = []
    for face in solid.Faces:
        surface = face.Surface
        if type(surface).__name__ == "BSplineSurface":
            out.append((np.array([[tuple(p) for p in row] for row in surface.getPoles()]),
                        surface.getUKnots() + surface.getVKnots()))
    return out, solid.Volume


class PerFaceTest(unittest.TestCase):

    def test_outside_a_call_nothing_is_kept(self):
        box = Part.makeBox(1, 2, 3)
        made, make = _counting()
        call_cache.per_face("t", box.Faces[0], make)
        call_cache.per_face("t", box.Faces[0], make)
        self.assertEqual(len(made), 2)

    def test_within_a_call_once_per_face_and_orientation(self):
        box = Part.makeBox(1, 2, 3)
        made, make = _counting()
        with call_cache.one_call():
            first = call_cache.per_face("t", box.Faces[0], make)
            # a new Python object of the same face: the same entry
            self.assertEqual(call_cache.per_face("t", box.Faces[0], make), first)
            self.assertEqual(len(made), 1)
            reversed_face = box.Faces[0].reversed()
            self.assertNotEqual(call_cache.per_face("t", reversed_face, make), first)
            self.assertNotEqual(call_cache.per_face("t", box.Faces[1], make), first)
            # tables are separate
            self.assertNotEqual(call_cache.per_face("u", box.Faces[0], make), first)
            self.assertEqual(len(made), 4)
        # the call ended: made afresh
        call_cache.per_face("t", box.Faces[0], make)
        self.assertEqual(len(made), 5)

    def test_nested_calls_share_the_outer_cache(self):
        box = Part.makeBox(1, 2, 3)
        made, make = _counting()
        with call_cache.one_call():
            call_cache.per_face("t", box.Faces[2], make)
            with call_cache.one_call():
                call_cache.per_face("t", box.Faces[2], make)
            call_cache.per_face("t", box.Faces[2], make)
        self.assertEqual(len(made), 1)

    def test_cache_is_dropped_when_the_call_raises(self):
        with self.assertRaises(ValueError):
            with call_cache.one_call():
                raise ValueError("boom")
        self.assertIsNone(call_cache._active)

    def test_a_moved_copy_is_another_face(self):
        box = Part.makeBox(1, 2, 3)
        moved = box.copy()
        moved.translate(V(5, 0, 0))
        with call_cache.one_call():
            a = call_cache.oriented(box.Faces[0])
            b = call_cache.oriented(moved.Faces[0])
            self.assertIsNot(a, b)
            self.assertAlmostEqual(b.value(0.0, 0.0)[0] - a.value(0.0, 0.0)[0], 5.0, 12)
            self.assertIs(call_cache.oriented(box.Faces[0]), a)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class AnalyticSharingTest(unittest.TestCase):

    def test_same_surface_one_evaluator_that_agrees_with_freecad(self):
        cylinder = Part.makeCylinder(3, 5)
        face = [f for f in cylinder.Faces if type(f.Surface).__name__ == "Cylinder"][0]
        with call_cache.one_call():
            a = analytic_surface.describe(face.Surface, 1.0)
            b = analytic_surface.describe(face.Surface, 1.0)
            flipped = analytic_surface.describe(face.Surface, -1.0)
        self.assertIs(a, b)
        self.assertIsNot(a, flipped)
        surface = face.Surface
        for u, v in ((0.3, 1.2), (4.0, 3.5)):
            ours = a.derivatives(u, v)
            theirs = [surface.value(u, v)] + [surface.getDN(u, v, i, j) for i, j in
                                              ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))]
            for x, y in zip(ours, theirs):
                self.assertLess(max(abs(x[k] - y[k]) for k in range(3)), 1e-12)

    def test_a_different_radius_is_described_anew(self):
        with call_cache.one_call():
            a = analytic_surface.describe(Part.makeCylinder(3, 5).Faces[0].Surface, 1.0)
            b = analytic_surface.describe(Part.makeCylinder(4, 5).Faces[0].Surface, 1.0)
        self.assertIsNot(a, b)
        self.assertAlmostEqual(b.derivatives(0.0, 0.0)[0][0], 4.0, 12)


class TopologyLookupTest(unittest.TestCase):

    def test_index_and_ancestors_as_freecad_finds_them(self):
        shape = corpus.l_shape()
        with call_cache.one_call():
            for kind in ("Vertexes", "Edges", "Faces"):
                for sub in getattr(shape, kind):
                    self.assertEqual(index_in(shape, sub, kind), element_index(shape, sub, kind))
            for vertex in shape.Vertexes:
                for kind in (Part.Edge, Part.Face):
                    want = distinct(shape.ancestorsOfType(vertex, kind))
                    got = ancestors(shape, vertex, kind)
                    self.assertEqual(len(got), len(want))
                    self.assertTrue(all(a.isSame(b) for a, b in zip(got, want)))
                    got.pop()          # callers get their own list
                    self.assertEqual(len(ancestors(shape, vertex, kind)), len(want))
        self.assertIsNone(index_in(shape, Part.makeBox(1, 1, 1).Vertexes[0], "Vertexes"))


class EndCutInterpolationTest(unittest.TestCase):

    def test_through_is_interpolate_bit_for_bit(self):
        rng = np.random.default_rng(3)
        for count in (6, 11, 23, 30):
            params = np.sort(np.r_[0.0, rng.uniform(0.0, 1.0, count - 2), 1.0])
            values = np.c_[rng.normal(size=count), params]
            basis = interpolation_basis(list(params), 5)
            mids = 0.5 * (params[:-1] + params[1:])
            poles, at_mids = end_trim._through(basis, list(params), values, mids)
            want = interpolate(basis, list(params), values)
            self.assertTrue(np.array_equal(poles, want))
            self.assertTrue(np.array_equal(at_mids, basis.matrix(mids) @ want))


class RoundingWithoutCacheTest(unittest.TestCase):
    """The cache shares descriptions; it must not change a single bit of a rounding."""

    def _round(self, case, continuity):
        return _fingerprint(round_edges(case.shape, case.edges, case.radius, continuity,
                                        **case.options))

    def test_same_solid_with_and_without_the_cache(self):
        cases = {c.name: c for c in corpus.cases() + corpus.vertex_cases()}
        for name, continuity in (("wedge_60", "G2"), ("cylinder_end", "G1"),
                                 ("cube_corner", "G2"), ("l_all_edges", "G2")):
            case = cases[name]
            cached = self._round(case, continuity)
            original = call_cache.one_call
            call_cache.one_call = contextlib.nullcontext
            try:
                plain = self._round(case, continuity)
            finally:
                call_cache.one_call = original
            self.assertEqual(len(cached[0]), len(plain[0]), name)
            for (p, k), (q, m) in zip(cached[0], plain[0]):
                self.assertTrue(np.array_equal(p, q), name)
                self.assertEqual(k, m, name)
            self.assertAlmostEqual(cached[1], plain[1], 9, name)


if __name__ == "__main__":
    unittest.main()
