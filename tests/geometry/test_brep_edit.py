# SPDX-License-Identifier: GPL-3.0-or-later
"""replace_corner on real faces: a corner cut off by an edge through the face's own
vertices (shared) or through coincident copies of them (joined by ShapeFix now, or
left to the sewing that follows)."""

import unittest

import FreeCAD
import Part

from DNurbsWorkbench.geometry import brep_edit

V = FreeCAD.Vector


def _top_and_corner():
    box = Part.makeBox(10, 10, 10)
    top = [f for f in box.Faces if abs(f.CenterOfMass.z - 10) < 1e-9][0]
    corner = [v for v in top.Vertexes if (v.Point - V(10, 10, 10)).Length < 1e-9][0]
    return top, corner


def _far_ends(face, corner):
    """The other ends (A, B) of the face's two edges at ``corner``."""
    ends = []
    for edge in face.Edges:
        if any(v.isSame(corner) for v in edge.Vertexes):
            ends += [v for v in edge.Vertexes if not v.isSame(corner)]
    return ends


class TestReplaceCorner(unittest.TestCase):
    def test_shared_vertices(self):
        top, corner = _top_and_corner()
        a, b = _far_ends(top, corner)
        cut = Part.Edge(a, b)                     # a line through those very vertices
        new, joined = brep_edit.replace_corner_unjoined(top, corner, cut)
        self.assertTrue(joined)
        self.assertTrue(new.isValid())
        self.assertEqual(len(new.Edges), 3)
        self.assertAlmostEqual(new.Area, 50.0, places=9)
        self.assertFalse(any(v.isSame(corner) for v in new.Vertexes))

    def test_coincident_vertices_are_left_to_the_sewing(self):
        top, corner = _top_and_corner()
        a, b = _far_ends(top, corner)
        cut = Part.makeLine(a.Point, b.Point)      # vertices of its own
        new, joined = brep_edit.replace_corner_unjoined(top, corner, cut)
        self.assertFalse(joined)
        self.assertEqual(len(new.Vertexes), 5)     # the cut's two next to A and B
        brep_edit.join_vertices(new)
        self.assertTrue(new.isValid())
        self.assertEqual(len(new.OuterWire.OrderedEdges), 3)
        self.assertAlmostEqual(new.Area, 50.0, places=9)
        # replace_corner joins them itself
        joined_face = brep_edit.replace_corner(top, corner, cut)
        self.assertTrue(joined_face.isValid())
        self.assertEqual(len(joined_face.OuterWire.OrderedEdges), 3)

    def test_cut_away_from_the_corner_is_refused(self):
        top, corner = _top_and_corner()
        with self.assertRaises(brep_edit.CornerMismatch):
            brep_edit.replace_corner_unjoined(top, corner, Part.makeLine(V(1, 0, 10),
                                                                         V(0, 1, 10)))
        other = Part.makeBox(1, 1, 1).Vertexes[0]
        with self.assertRaises(brep_edit.CornerMismatch):
            brep_edit.replace_corner(top, other, Part.makeLine(V(0, 0, 10), V(1, 1, 10)))


if __name__ == "__main__":
    unittest.main()
