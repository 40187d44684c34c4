# SPDX-License-Identifier: GPL-3.0-or-later
"""Straight edges between faces invariant along them (translated.py): the moved
section at s = 0 against the rolling ball solved afresh (ChainSource) on real faces,
the chain extended past the edge's ends and with the G2 rows of an apex's blends;
faces that are not invariant, curved edges and chains of several links are not taken;
the rounding with the shortcut against the rounding without it."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry import round_edges
from DNurbsWorkbench.geometry.chain import ChainSource, build_chain
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from DNurbsWorkbench.geometry.translated import (TranslatedSource, elementary_invariant,
                                                 invariant, straight, translated_source)
from tests.geometry import corpus

V = FreeCAD.Vector
VECTORS = ("p1", "n1", "d1", "p2", "n2", "d2", "uv1", "uv2")
SCALARS = ("k1", "k2", "a1", "a2", "ball_curvature")
# how far past both ends of the edge the sections are compared (mm)
EXT = (4.0, 5.5)


def _edge_between(shape, start, end):
    """Name of the edge of ``shape`` from ``start`` to ``end`` (either way round)."""
    for i, edge in enumerate(shape.Edges):
        ends = {tuple(round(c, 6) for c in v.Point) for v in edge.Vertexes}
        if ends == {tuple(start), tuple(end)}:
            return "Edge%d" % (i + 1)
    raise AssertionError("no edge from %s to %s" % (start, end))


def _sources(shape, name, radius, continuity="G2"):
    """(candidate ChainSource, independent ChainSource) of the chain through ``name``."""
    def fresh():
        chain = build_chain(shape, name, shape.getElement(name), {})
        return ChainSource(chain, radius, 0.9, continuity)
    return fresh(), fresh()


def _worst(test, moved, solved, length):
    """Largest difference of every section field over the extended range."""
    worst = 0.0
    for s in np.linspace(-EXT[0], length + EXT[1], 13):
        a, b = solved.section(s, 0), moved.section(s, 0)
        for field in VECTORS:
            worst = max(worst, float(np.abs(np.subtract(getattr(a, field),
                                                        getattr(b, field))).max()))
        for field in SCALARS:
            worst = max(worst, abs(getattr(a, field) - getattr(b, field)))
    return worst


def _half_solid(kind):
    """Half a cylinder or cone (its straight edges lie between the cut plane and the
    curved side)."""
    if kind == "cylinder":
        return Part.makeCylinder(10, 20, V(0, 0, 0), V(0, 0, 1), 180)
    return Part.makeCone(10, 4, 10, V(0, 0, 0), V(0, 0, 1), 180)


class TestSameSections(unittest.TestCase):
    """The moved sections are the solved ones to round-off."""

    def _check(self, shape, name, radius, label):
        for continuity in ("G1", "G2"):
            with self.subTest(case=label, continuity=continuity):
                candidate, solved = _sources(shape, name, radius, continuity)
                moved = translated_source(candidate, EXT)
                self.assertIsInstance(moved, TranslatedSource, label)
                # the ball is solved to 1e-12 max(1, r) (contact.solve_ball)
                self.assertLess(_worst(self, moved, solved, solved.chain.length),
                                2e-12 * max(1.0, radius))

    def test_planes_convex_and_concave(self):
        for angle in (30, 45, 60, 90, 120, 150):
            for convex in (True, False):
                shape, edges = corpus.wedge(angle, convex=convex)
                self._check(shape, edges[0], 2.0, "wedge %d %s" % (angle, convex))

    def test_plane_and_cylinder_along_its_axis(self):
        shape = _half_solid("cylinder")
        self._check(shape, _edge_between(shape, (10, 0, 0), (10, 0, 20)), 2.0, "half cylinder")

    def test_surface_of_extrusion(self):
        shape = corpus.bspline_top_prism()
        name = _edge_between(shape, (20, 0, 8), (20, 15, 8))
        self.assertIn("SurfaceOfExtrusion",
                      [type(f.Surface).__name__ for f in shape.ancestorsOfType(
                          shape.getElement(name), Part.Face)])
        self._check(shape, name, 1.5, "extrusion / plane")

    def test_bspline_extrusion(self):
        # every face a B-spline surface, the edge a degree-1 B-spline curve
        shape = corpus.bspline_top_prism().toNurbs().Solids[0]
        self._check(shape, _edge_between(shape, (20, 0, 8), (20, 15, 8)), 1.5,
                    "B-spline extrusion")
        box = Part.makeBox(20, 20, 20).toNurbs().Solids[0]
        self._check(box, _edge_between(box, (0, 0, 20), (20, 0, 20)), 3.0, "B-spline box")

    def test_g2_rows_with_the_ball_offset(self):
        # an apex's blends hold G2 rows to the faces' curvature plus the ball's
        shape = _half_solid("cylinder")
        name = _edge_between(shape, (10, 0, 0), (10, 0, 20))
        candidate, solved = _sources(shape, name, 2.0, "G1")
        moved = translated_source(candidate, EXT)
        moved.section(3.0)                      # made before the rows change
        offset = -candidate.side / 2.0
        moved.hold_g2_rows(offset)
        solved.hold_g2_rows(offset)
        self.assertEqual(moved.ball_offset, offset)
        self.assertEqual(moved.continuity, "G2")
        self.assertLess(_worst(self, moved, solved, solved.chain.length), 1e-12)
        # the curvature rows really changed: the ball's curvature is in them
        plain = _sources(shape, name, 2.0, "G2")[1]
        self.assertAlmostEqual(moved.section(3.0).k1 - plain.section(3.0).k1, offset,
                               delta=1e-12)


class TestNotTaken(unittest.TestCase):
    """Faces that change along the edge, curved edges and longer chains keep the
    general path."""

    def test_cone_along_a_generatrix(self):
        shape = _half_solid("cone")
        name = _edge_between(shape, (4, 0, 10), (10, 0, 0))
        self.assertEqual(type(shape.getElement(name).Curve).__name__, "Line")
        self.assertIsNone(translated_source(_sources(shape, name, 1.0)[0], EXT))

    def test_bspline_face_that_is_no_extrusion(self):
        # the loft's top changes along y; its edge at x = 20 is straight
        shape = corpus.bspline_loft()
        name = _edge_between(shape, (20, 0, 8), (20, 15, 8))
        self.assertTrue(straight(shape.getElement(name).Curve, 1e-10))
        self.assertIsNone(translated_source(_sources(shape, name, 1.5)[0], EXT))

    def test_tilted_cylinder(self):
        # a cylinder moved along other than its axis is not itself again
        cylinder = OrientedSurface(Part.makeCylinder(5, 10).Faces[0])
        points = [np.array((5.0, 0.0, 2.0)), np.array((0.0, 5.0, 4.0))]
        along = [np.array((0.0, 0.0, d)) for d in (-3.0, 7.0)]
        self.assertTrue(invariant(cylinder, points, along, 1e-10))
        a = math.radians(5.0)
        tilted = [np.array((0.0, math.sin(a), math.cos(a))) * d for d in (-3.0, 7.0)]
        self.assertFalse(invariant(cylinder, points, tilted, 1e-10))
        # the test on the axis agrees with the probes
        z, tilt = np.array((0.0, 0.0, 1.0)), tilted[1] / 7.0
        self.assertTrue(elementary_invariant(cylinder, z, 7.0, 1e-10))
        self.assertFalse(elementary_invariant(cylinder, tilt, 7.0, 1e-10))
        plane = OrientedSurface(Part.makeBox(1, 1, 1).Faces[0])      # x = 0
        in_plane = np.array((0.0, 0.6, 0.8))
        self.assertTrue(elementary_invariant(plane, in_plane, 7.0, 1e-10))
        self.assertTrue(invariant(plane, points, [in_plane * 7.0], 1e-10))
        out = np.array((math.sin(a), 0.0, math.cos(a)))      # 5 degrees out of it
        self.assertFalse(elementary_invariant(plane, out, 7.0, 1e-10))
        self.assertFalse(invariant(plane, points, [out * 7.0], 1e-10))
        cone = OrientedSurface(Part.makeCone(5, 2, 10).Faces[0])
        self.assertIsNone(elementary_invariant(cone, z, 7.0, 1e-10))

    def test_curved_edges(self):
        cases = {c.name: c for c in corpus.cases()}
        for label in ("extrusion_top", "bspline_prism", "cylinder_rim"):
            case = cases[label]
            source = _sources(case.shape, case.edges[0], case.radius)[0]
            self.assertIsNone(translated_source(source, EXT), label)

    def test_chains_of_several_links(self):
        case = {c.name: c for c in corpus.cases()}["corner_chain"]
        source = _sources(case.shape, case.edges[0], case.radius)[0]
        self.assertGreater(len(source.chain.links), 1)
        self.assertIsNone(translated_source(source, EXT))

    def test_straight(self):
        line = Part.LineSegment(V(0, 0, 0), V(3, 1, 2)).toShape().Curve
        self.assertTrue(straight(line, 1e-10))
        polyline = Part.BSplineCurve()
        polyline.buildFromPolesMultsKnots([V(0, 0, 0), V(1, 1, 0), V(3, 3, 0)], [2, 1, 2],
                                          [0, 0.4, 1], False, 1)
        self.assertTrue(straight(polyline, 1e-10))
        bent = Part.BSplineCurve()
        bent.buildFromPolesMultsKnots([V(0, 0, 0), V(1, 1.001, 0), V(3, 3, 0)], [2, 1, 2],
                                      [0, 0.4, 1], False, 1)
        self.assertFalse(straight(bent, 1e-10))
        back = Part.BSplineCurve()        # along one line, but turning back on it
        back.buildFromPolesMultsKnots([V(0, 0, 0), V(4, 4, 0), V(3, 3, 0)], [2, 1, 2],
                                      [0, 0.4, 1], False, 1)
        self.assertFalse(straight(back, 1e-10))
        cubic = Part.BSplineCurve()
        cubic.interpolate([V(0, 0, 0), V(1, 1, 0), V(2, 2, 0), V(3, 3, 0)])
        self.assertFalse(straight(cubic, 1e-10))
        self.assertFalse(straight(Part.Circle(), 1e-10))

    def test_not_a_chain_source(self):
        self.assertIsNone(translated_source(object(), EXT))


def _blend_poles(shape):
    """Pole arrays of the B-spline faces, in the order of their poles' centroids (the
    result's face order follows OpenCASCADE's maps, not the blends')."""
    poles = [np.array([[tuple(p) for p in row] for row in f.Surface.getPoles()])
             for f in shape.Faces if type(f.Surface).__name__ == "BSplineSurface"]
    return sorted(poles, key=lambda p: tuple(np.round(p.reshape(-1, 3).mean(axis=0), 6)))


class TestRounding(unittest.TestCase):
    """round_edges with the shortcut gives the solid it gives without."""

    def test_same_blends(self):
        cases = {c.name: c for c in corpus.cases()}
        for label in ("box_edge", "notch_120", "cylinder_end", "nurbs_box"):
            case = cases[label]
            for continuity in ("G1", "G2"):
                with self.subTest(case=label, continuity=continuity):
                    fast = round_edges(case.shape, case.edges, case.radius, continuity)
                    slow = round_edges(case.shape, case.edges, case.radius, continuity,
                                       shortcuts=False)
                    a, b = _blend_poles(fast), _blend_poles(slow)
                    self.assertEqual([p.shape for p in a], [p.shape for p in b])
                    for p, q in zip(a, b):
                        self.assertLess(np.abs(p - q).max(), 1e-9)
                    self.assertAlmostEqual(fast.Volume, slow.Volume,
                                           delta=1e-9 * slow.Volume)


if __name__ == "__main__":
    unittest.main()
