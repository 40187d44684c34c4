# SPDX-License-Identifier: GPL-3.0-or-later
"""The edge's local shape (EdgeSides, edge_shape) against the prisms' known dihedral
angles, the chain's ends (one EdgeEnd per end, the re-entrant check) against the
solid's topology read directly, the error for a face the edge does not bound, and
the bucketed ElementIndex against the linear element_index."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench.geometry.chain import build_chain
from DNurbsWorkbench.geometry.edge_kind import EdgeSides, edge_shape
from DNurbsWorkbench.geometry.topology import ElementIndex, edge_faces, element_index
from tests.geometry import corpus

V = FreeCAD.Vector


class EdgeSidesTest(unittest.TestCase):
    def test_dihedral_angles(self):
        """Convex wedges have interior angle a; notches of opening a are concave with
        interior angle a as well (seen from outside the material the faces open by a)."""
        for degrees in (30.0, 60.0, 120.0, 150.0):
            for convex in (True, False):
                shape, (name,) = corpus.wedge(degrees, convex)
                edge = shape.Edges[int(name[4:]) - 1]
                faces = edge_faces(shape, "Edge", edge)
                sides = EdgeSides(edge, faces[0], faces[1])
                first, last = edge.ParameterRange
                for t in np.linspace(first, last, 4):
                    got = sides.at(t)
                    self.assertEqual(got.convex, convex)
                    self.assertAlmostEqual(math.degrees(got.angle), degrees, places=9)
                    # the tangent is the prism's axis; m1, m2 square to it, unit length
                    self.assertAlmostEqual(abs(got.tangent[2]), 1.0, places=12)
                    for m in (got.m1, got.m2):
                        self.assertAlmostEqual(float(np.linalg.norm(m)), 1.0, places=12)
                        self.assertAlmostEqual(float(m.dot(got.tangent)), 0.0, places=12)
                    once = edge_shape(edge, faces[0], faces[1], t)
                    for name in ("point", "tangent", "m1", "m2", "n1", "n2"):
                        np.testing.assert_array_equal(getattr(once, name), getattr(got, name))

    def test_cylinder_rim(self):
        """The rim of a cylinder: a right angle all round, convex."""
        cylinder = Part.makeCylinder(10, 5)
        rim = [e for e in cylinder.Edges if e.isClosed() and abs(e.BoundBox.ZMax - 5) < 1e-9
               and e.Curve.TypeId == "Part::GeomCircle"][0]
        faces = edge_faces(cylinder, "Edge", rim)
        sides = EdgeSides(rim, faces[0], faces[1])
        for t in np.linspace(0.0, 2 * math.pi, 7):
            got = sides.at(t)
            self.assertTrue(got.convex)
            self.assertAlmostEqual(math.degrees(got.angle), 90.0, places=9)

    def test_face_not_along_edge(self):
        box = Part.makeBox(10, 10, 10)
        edge = box.Edges[0]
        other = [f for f in box.Faces if not any(e.isSame(edge) for e in f.Edges)][0]
        with self.assertRaises(ValueError):
            EdgeSides(edge, other, edge_faces(box, "Edge1", edge)[0])


class ChainEndsTest(unittest.TestCase):
    def test_box_edge_ends(self):
        """Each end of a box edge: its own vertex, the third face there (the one not
        along the edge), no refusal."""
        box = Part.makeBox(20, 20, 20)
        for index, edge in enumerate(box.Edges):
            chain = build_chain(box, "Edge%d" % (index + 1), edge, {})
            self.assertEqual(len(chain.ends), 2)
            ends = chain.ends
            self.assertFalse(ends[0].vertex.isSame(ends[1].vertex))
            for end in ends:
                self.assertTrue(any(end.vertex.isSame(v) for v in edge.Vertexes))
                self.assertIsNone(end.refusal)
                faces_at = box.ancestorsOfType(end.vertex, Part.Face)
                along = box.ancestorsOfType(edge, Part.Face)
                third = [f for f in faces_at if not any(f.isSame(g) for g in along)]
                self.assertTrue(end.face.isSame(third[0]))
                self.assertEqual(end.param, edge.parameterAt(end.vertex))

    def test_reentrant_end(self):
        """An L's outer edge ending at the inner corner's vertex: that end's face turns
        back round it (a refusal kept for later), the other end is a plain corner."""
        shape = corpus.l_shape()
        hits = 0
        for index, edge in enumerate(shape.Edges):
            faces = edge_faces(shape, "Edge", edge)
            chain = build_chain(shape, "Edge%d" % (index + 1), edge, {})
            for end in chain.ends:
                if end.refusal is None or end.face is None:
                    continue
                self.assertIn("re-entrant corner", str(end.refusal))
                hits += 1
            self.assertEqual(len(faces), 2)
        self.assertGreater(hits, 0)


class ElementIndexTest(unittest.TestCase):
    def test_same_as_element_index(self):
        """The bucketed index answers as the linear search, for every sub-shape of a
        solid (found in another solid's lists too: isSame is what counts), and None for
        shapes not in it (a copy, another solid's vertex)."""
        solid = corpus.build_round_bracket()
        other = Part.makeBox(3, 3, 3)
        for kind in ("Vertexes", "Edges", "Faces"):
            index = ElementIndex(solid, kind)
            for i, sub in enumerate(getattr(solid, kind)):
                self.assertEqual(index(sub), i)
                self.assertEqual(index(sub), element_index(solid, sub, kind))
            for sub in getattr(other, kind) + [getattr(solid, kind)[0].copy()]:
                self.assertIsNone(index(sub))
                self.assertIsNone(element_index(solid, sub, kind))
        # the vertices of edges and faces are the solid's own
        index = ElementIndex(solid, "Vertexes")
        for edge in solid.Edges:
            for vertex in edge.Vertexes:
                self.assertEqual(index(vertex), element_index(solid, vertex, "Vertexes"))


if __name__ == "__main__":
    unittest.main()
