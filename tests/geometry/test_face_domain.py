# SPDX-License-Identifier: GPL-3.0-or-later
"""FaceDomain.contains against OpenCASCADE's own classifier (Face.isPartOfDomain) on
the faces of real solids: random points over and around each face's parameter box,
and points on, just inside and just outside every boundary curve."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry.face_domain import FaceDomain
from tests.geometry import corpus

V = FreeCAD.Vector


def _probe_points(face, rng, count=120):
    u0, u1, v0, v1 = face.ParameterRange
    points = list(zip(rng.uniform(u0 - 1.0, u1 + 1.0, count), rng.uniform(v0 - 1.0, v1 + 1.0, count)))
    for edge in face.Edges:
        curve, first, last = face.curveOnSurface(edge)[:3]
        for t in np.linspace(first, last, 5):
            p = curve.value(t)
            for eps in (0.0, 1e-9, 1e-7, 1e-5, 1e-3, -1e-3):
                points += [(p.x + eps, p.y + eps), (p.x - eps, p.y + eps)]
    return points


def _solids():
    plate = Part.makeBox(40, 30, 5).cut(Part.makeCylinder(4, 20, V(12, 15, -5)))
    bossed = Part.makeBox(30, 30, 10).fuse(Part.makeCylinder(5, 6, V(15, 15, 10))).removeSplitter()
    slot = Part.makeBox(30, 20, 10).cut(Part.makeBox(10, 30, 4, V(10, -5, 6)))
    return [plate, bossed, slot, corpus.build_round_bracket(), corpus.l_shape(),
            corpus.wedge(60.0)[0], corpus.wedge(120.0, convex=False)[0]] + _curved()


def _curved():
    """Solids with curved faces bounded by isolines (their seams walked both ways) and
    by other curves."""
    cases = {c.name: c.shape for c in corpus.cases()}
    quarter = Part.makeCylinder(5, 10, V(0, 0, 0), V(0, 0, 1), 90)
    return [cases["torus_on_plate"], cases["sphere_on_plate"], cases["cylinder_end"],
            quarter, Part.makeSphere(3), Part.makeCone(4, 1, 5), Part.makeTorus(5, 1.5),
            Part.makeCylinder(3, 5).cut(Part.makeBox(2, 2, 10, V(2, -1, -1)))]


class FaceDomainTest(unittest.TestCase):
    def test_agrees_with_occt(self):
        rng = np.random.default_rng(7)
        fast = checked = 0
        for solid in _solids():
            for face in solid.Faces:
                domain = FaceDomain(face)
                for u, v in _probe_points(face, rng):
                    self.assertEqual(domain.contains(u, v), face.isPartOfDomain(u, v),
                                     "face of %s at (%r, %r)" % (face.Surface, u, v))
                    checked += 1
                    if domain.segments is not None:
                        fast += domain._surely_inside(u, v)
        # the shortcut must really be taken (most plane faces are polygons and circles)
        self.assertGreater(fast, checked // 10)

    def test_holes_and_circles(self):
        """A plate with a round hole: inside the hole is off the face, next to it on."""
        plate = Part.makeBox(40, 30, 5).cut(Part.makeCylinder(4, 20, V(12, 15, -5)))
        top = [f for f in plate.Faces if abs(f.CenterOfMass.z - 5) < 1e-9][0]
        domain = FaceDomain(top)
        self.assertEqual(len(domain.circles), 1)
        for x, y in ((12, 15), (14, 15), (17, 15), (30, 15), (12, 20.5)):
            u, v = top.Surface.parameter(V(x, y, 5))
            inside_hole = math.hypot(x - 12, y - 15) < 4
            self.assertEqual(domain.contains(u, v), not inside_hole)
            self.assertEqual(domain.contains(u, v), top.isPartOfDomain(u, v))

    def test_other_faces_ask_occt(self):
        """Plane faces bounded by arcs, and curved faces with a curve on the surface
        that is not straight, keep OpenCASCADE's answer only."""
        cylinder = Part.makeCylinder(5, 10, V(0, 0, 0), V(0, 0, 1), 90)
        for face in cylinder.Faces:
            domain = FaceDomain(face)
            if type(face.Surface).__name__ == "Plane" and any(
                    type(face.curveOnSurface(e)[0]).__name__ == "Circle2d" for e in face.Edges):
                self.assertIsNone(domain.segments)
        # a box's corner cut by a sphere: the sphere face's curves are not isolines
        ball = Part.makeSphere(3).common(Part.makeBox(5, 5, 5, V(-1, -1, -1)))
        curved = [f for f in ball.Faces if type(f.Surface).__name__ == "Sphere"]
        self.assertTrue(curved)
        for face in curved:
            kinds = {type(face.curveOnSurface(e)[0]).__name__ for e in face.Edges}
            if kinds - {"Line2d", "Line2dSegment"}:
                self.assertIsNone(FaceDomain(face).segments)

    def test_curved_faces_bounded_by_isolines_are_polygons(self):
        """The torus, sphere and cylinder faces of the corpus (seams walked both ways)
        get the shortcut, and it is taken away from their boundary."""
        cases = {c.name: c.shape for c in corpus.cases()}
        for name, kind in (("torus_on_plate", "Toroid"), ("sphere_on_plate", "Sphere"),
                           ("cylinder_end", "Cylinder")):
            faces = [f for f in cases[name].Faces if type(f.Surface).__name__ == kind]
            self.assertTrue(faces, name)
            for face in faces:
                domain = FaceDomain(face)
                self.assertIsNotNone(domain.segments, name)
                u0, u1, v0, v1 = face.ParameterRange
                u, v = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
                self.assertTrue(domain._surely_inside(u, v), name)
                self.assertTrue(face.isPartOfDomain(u, v), name)
                # a period away: not claimed here (OpenCASCADE wraps it)
                self.assertFalse(domain._surely_inside(u + 2 * math.pi, v), name)


if __name__ == "__main__":
    unittest.main()
