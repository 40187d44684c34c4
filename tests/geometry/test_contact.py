# SPDX-License-Identifier: GPL-3.0-or-later
"""Rolling-ball contact points against closed forms, OCCT's fillets and OCCT's
offset-surface intersections (independent references)."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry.spine import Spine
from DNurbsWorkbench.geometry.topology import edge_faces
from tests.geometry import corpus

V = FreeCAD.Vector


def _spine(case, radius=None):
    name = case.edges[0]
    edge = case.shape.getElement(name)
    faces = edge_faces(case.shape, name, edge)
    return Spine(edge, faces[0], faces[1], radius or case.radius), edge


def _cases():
    return {c.name: c for c in corpus.cases()}


class TestPlanarWedges(unittest.TestCase):
    """Two planes at interior angle theta: the contact lines lie r cot(theta/2) from the edge."""

    def test_distance_from_edge(self):
        for convex in (True, False):
            for angle in (30, 45, 60, 90, 120, 150):
                shape, edges = corpus.wedge(angle, convex=convex)
                case = corpus.Case("w", shape, edges, 1.7, "")
                spine, edge = _spine(case)
                self.assertEqual(spine.shape.convex, convex)
                self.assertAlmostEqual(math.degrees(spine.shape.angle), angle, places=9)
                expected = 1.7 / math.tan(math.radians(angle) / 2)
                for t in np.linspace(2.0, 18.0, 5):
                    ball = spine.contact(t)
                    axis = np.array([0.0, 0.0, 1.0])
                    for p in (ball.p1, ball.p2):
                        radial = p - axis * p.dot(axis)          # the edge is the z axis
                        self.assertAlmostEqual(np.linalg.norm(radial), expected, places=9)
                        self.assertAlmostEqual(p[2], t, places=9)
                    # the centre is r from both contact points, along the normals
                    for p, n in ((ball.p1, ball.n1), (ball.p2, ball.n2)):
                        side = 1.0 if convex else -1.0
                        self.assertLess(np.linalg.norm(ball.center - (p - side * 1.7 * n)), 1e-9)


# On free-form faces OCCT's fillet walks its contact curves approximately: on the
# loft's BSpline face they are up to 1e-3 mm off the exact rolling-ball locus
# (our points meet the ball conditions to 1e-13 mm, TestBallConditions).  The
# offset-intersection test below is the tight independent check there.
FREE_FORM = ("extrusion_top", "bspline_face")
FREE_FORM_TOL = 2e-3


class TestBallConditions(unittest.TestCase):
    """Each contact point lies on its face, r from the centre, along the face normal
    (checked with OCCT's projection and normals)."""

    def test_all_cases(self):
        for case in corpus.cases():
            spine, edge = _spine(case)
            first, last = edge.ParameterRange
            for s in (0.1, 0.5, 0.9):
                ball = spine.contact(first + s * (last - first))
                for p, face in ((ball.p1, spine.face1), (ball.p2, spine.face2)):
                    u, v = face.Surface.parameter(V(*p))
                    foot = np.array(tuple(face.Surface.value(u, v)))
                    n = np.array(tuple(face.normalAt(u, v)))
                    arm = ball.center - p
                    self.assertLess(np.linalg.norm(foot - p), 1e-10, case.name)
                    self.assertAlmostEqual(np.linalg.norm(arm), case.radius, delta=1e-10)
                    self.assertLess(np.linalg.norm(np.cross(arm, n)) / case.radius, 1e-9,
                                    case.name)


class TestAgainstOpenCascadeFillet(unittest.TestCase):
    """makeFillet's blend is bounded by the same rolling-ball contact curves."""

    def test_contact_points_on_fillet_boundaries(self):
        cases = _cases()
        for name in ("box_edge", "l_inner", "wedge_60", "notch_120", "cylinder_rim",
                     "boss_on_plate", "cone_base", "sphere_on_plate", "extrusion_top",
                     "bspline_face"):
            case = cases[name]
            spine, edge = _spine(case)
            fillet = case.shape.makeFillet(case.radius, [edge])
            boundary = Part.Compound([e for f in fillet.Faces for e in f.Edges])
            first, last = edge.ParameterRange
            for s in (0.2, 0.5, 0.8):
                ball = spine.contact(first + s * (last - first))
                for p in (ball.p1, ball.p2):
                    d = boundary.distToShape(Part.Vertex(V(*p)))[0]
                    self.assertLess(d, FREE_FORM_TOL if name in FREE_FORM else 2e-6,
                                    "%s: contact point %.2e mm off OCCT's" % (name, d))


class TestAgainstOffsetIntersection(unittest.TestCase):
    """The ball centres lie on the intersection of the two offset surfaces (OCCT)."""

    def test_free_form_faces(self):
        cases = _cases()
        for name in ("bspline_face", "extrusion_top", "revolution_rim", "cone_base"):
            case = cases[name]
            spine, edge = _spine(case)
            offsets = []
            for face, surf in ((spine.face1, spine.s1), (spine.face2, spine.s2)):
                # OffsetSurface offsets along the surface's own normal
                offsets.append(Part.OffsetSurface(face.Surface, -spine.side * surf.sign *
                                                  spine.radius))
            curves = offsets[0].intersectSS(offsets[1])
            spine_curves = Part.Compound([c.toShape() for c in curves])
            first, last = edge.ParameterRange
            for s in (0.25, 0.5, 0.75):
                ball = spine.contact(first + s * (last - first))
                d = spine_curves.distToShape(Part.Vertex(V(*ball.center)))[0]
                self.assertLess(d, 1e-6, "%s: centre %.2e mm off the offsets' intersection"
                                % (name, d))


if __name__ == "__main__":
    unittest.main()
