# SPDX-License-Identifier: GPL-3.0-or-later
"""Setbacks (issue 6): round_edges(..., setback=d) stops the blends d further back from
a corner of three planar faces; two four-sided patches fill the six-sided corner
(geometry/setback_corner.py, setback_faces.py).  Every new seam (patch / blend,
patch / face, patch / patch) is measured by the independent checker as
validation.py does, against the limits of issue 5."""

import math
import os
import tempfile
import unittest

import FreeCAD
import Part

from DNurbsWorkbench.geometry import RoundError, round_edges
from DNurbsWorkbench.geometry.continuity import shape_seams
from tests.geometry import corpus

V = FreeCAD.Vector
GAP, ANGLE, R_DK = 1e-7, 1e-4, 1e-3


def _prism():
    """A triangular prism, 10 mm high, its corners 67.4, 38.7 and 73.9 degrees: the
    end sections at its vertices meet skewed."""
    return corpus.prism([(0, 0), (20, 0), (5, 12)], 10)


def geometry(solid):
    """The solid's faces as sorted (surface type, poles or placement, area) keys: equal
    for the same result (the BRep text also holds the order of its locations, which
    differs between two runs of the same code)."""
    out = []
    for face in solid.Faces:
        surface = face.Surface
        if hasattr(surface, "getPoles"):
            key = tuple(tuple(p) for row in surface.getPoles() for p in row)
        else:
            key = (tuple(surface.Position), tuple(surface.Axis))
        out.append((surface.TypeId, key, face.Area))
    return sorted(out)


def cases():
    """(name, shape, edge names, radius, setback, corners)."""
    box = Part.makeBox(20, 20, 20)
    pocket = corpus.rectangular_pocket()
    vertex = {c.name: c for c in corpus.vertex_cases()}
    prism = _prism()
    return [
        ("cube_corner", box, corpus.at_vertex(box, V(20, 20, 20)), 3.0, 1.5, 1),
        ("box_all_edges", box, ["Edge%d" % (i + 1) for i in range(12)], 3.0, 1.0, 8),
        ("pocket_all_edges", pocket, vertex["pocket_all_edges"].edges, 2.0, 1.0, 4),
        ("prism_all_edges", prism, corpus.every_edge(prism), 1.0, 0.5, 6),
    ]


class _Setbacks:
    continuity = "G2"

    @classmethod
    def setUpClass(cls):
        cls.cases = cases()
        cls.results, cls.reports = {}, {}
        for name, shape, edges, radius, setback, _ in cls.cases:
            report = {}
            try:
                cls.results[name] = round_edges(shape, edges, radius, cls.continuity,
                                                setback=setback, report=report)
            except ValueError as exc:
                cls.results[name] = exc
            cls.reports[name] = report

    def result(self, name):
        out = self.results[name]
        if isinstance(out, Exception):
            self.fail("%s: %s" % (name, out))
        return out

    def test_valid_closed_solid(self):
        for name, *_ in self.cases:
            with self.subTest(case=name):
                solid = self.result(name)
                shells = solid.Shells
                self.assertEqual((solid.isValid(), len(solid.Solids), len(shells),
                                  shells[0].isClosed()), (True, 1, 1, True))

    def test_two_patches_per_corner(self):
        for name, shape, edges, _, _, corners in self.cases:
            with self.subTest(case=name):
                new = corpus.new_faces(shape, self.result(name))
                self.assertEqual(len(new), len(edges) + 2 * corners)
                self.assertEqual(self.reports[name]["corners"], 2 * corners)

    def test_every_new_seam(self):
        for name, shape, _, radius, _, corners in self.cases:
            with self.subTest(case=name):
                solid = self.result(name)
                new = corpus.new_faces(shape, solid)
                seams = shape_seams(solid, new, samples=64, radius=radius)
                smooth = [s for s in seams if s["smooth"]]
                for s in seams:
                    self.assertLessEqual(s["gap"], GAP)
                for s in smooth:
                    self.assertLessEqual(s["angle"], ANGLE)
                    if self.continuity == "G2":
                        self.assertLessEqual(s["r_dk"], R_DK)
                # each corner: 3 patch / blend, 3 patch / face, 1 patch / patch seams
                indices = {i + 1 for i, f in enumerate(solid.Faces)
                           if any(f.isSame(g) for g in new) and f.Surface.NbUPoles > 8}
                between = [s for s in smooth if set(s["faces"]) <= indices]
                with_plane = [s for s in smooth if set(s["faces"]) & indices and
                              any(solid.Faces[i - 1].Surface.TypeId == "Part::GeomPlane"
                                  for i in s["faces"])]
                self.assertEqual(len(between), corners)
                self.assertEqual(len(with_plane), 3 * corners)

    def test_face_curves_continue_the_contact_curves(self):
        # where a face curve meets a contact curve on the face the boundary turns by
        # nothing (G1) and, in G2, the face curve starts straight like the contact line
        for name, shape, _, _, _, corners in self.cases:
            with self.subTest(case=name):
                solid = self.result(name)
                new = corpus.new_faces(shape, solid)
                checked = 0
                for face in solid.Faces:
                    if face.Surface.TypeId != "Part::GeomPlane":
                        continue
                    for edge in face.Edges:
                        owners = [f for f in solid.ancestorsOfType(edge, Part.Face)
                                  if any(f.isSame(g) for g in new)]
                        if not owners or owners[0].Surface.NbUPoles <= 8:
                            continue                    # not a face curve (a blend's)
                        for vertex in edge.Vertexes:
                            t = edge.parameterAt(vertex)
                            other = [e for e in face.Edges if not e.isSame(edge) and
                                     any(v.isSame(vertex) for v in e.Vertexes)]
                            self.assertEqual(len(other), 1)
                            a = edge.tangentAt(t)
                            b = other[0].tangentAt(other[0].parameterAt(vertex))
                            self.assertLess(a.cross(b).Length, 1e-8)
                            if self.continuity == "G2":
                                self.assertLess(edge.curvatureAt(t), 1e-6)
                            checked += 1
                self.assertEqual(checked, 2 * 3 * corners)

    def test_removed_volume(self):
        # near Part Fillet's, and more than the corner patch's without a setback (where
        # there is one: the prism's skewed corners are refused in G2 without)
        for name, shape, edges, radius, setback, _ in self.cases:
            with self.subTest(case=name):
                solid = self.result(name)
                fillet = shape.makeFillet(radius, [shape.getElement(n) for n in edges])
                ours = shape.Volume - solid.Volume
                occt = shape.Volume - fillet.Volume
                self.assertGreater(ours * occt, 0.0)
                self.assertGreater(ours / occt, 0.95)
                self.assertLess(ours / occt, 1.2)
                try:
                    without = round_edges(shape, edges, radius, self.continuity)
                except RoundError:
                    continue
                self.assertGreater(ours / (shape.Volume - without.Volume), 1.02)

    def test_step_round_trip(self):
        folder = tempfile.mkdtemp(prefix="dnurbs-setback-")
        for name, *_ in self.cases:
            with self.subTest(case=name):
                solid = self.result(name)
                path = os.path.join(folder, name + ".step")
                solid.exportStep(path)
                back = Part.read(path)
                self.assertTrue(back.isValid())
                self.assertEqual(len(back.Solids), 1)
                self.assertAlmostEqual(back.Volume, solid.Volume, delta=1e-6 * solid.Volume)


class TestSetbacksG2(_Setbacks, unittest.TestCase):
    continuity = "G2"

    def test_skewed_corner_with_and_without_setback(self):
        # without a setback a skewed G2 corner patch needs blends that end flat against
        # the faces (flat_ends.py); set back, two patches fill each corner instead and
        # the face curves continue the contact curves: one face more per corner
        name, shape, edges, radius, _, corners = self.cases[-1]
        plain = round_edges(shape, edges, radius, "G2")
        set_back = self.result(name)
        self.assertTrue(plain.isValid())
        self.assertTrue(set_back.isValid())
        self.assertEqual(len(set_back.Faces) - len(plain.Faces), corners)


class TestSetbacksG1(_Setbacks, unittest.TestCase):
    continuity = "G1"


class TestSetbackOption(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.box = Part.makeBox(20, 20, 20)
        cls.corner = corpus.at_vertex(cls.box, V(20, 20, 20))

    def test_zero_is_the_corner_patch(self):
        for continuity in ("G1", "G2"):
            with self.subTest(continuity=continuity):
                today = round_edges(self.box, self.corner, 3.0, continuity)
                zero = round_edges(self.box, self.corner, 3.0, continuity, setback=0.0)
                # the same faces, pole for pole (the code path is today's); OpenCASCADE's
                # volume of the same faces varies in the last digit with their order
                self.assertEqual(geometry(zero), geometry(today))
                self.assertAlmostEqual(zero.Volume, today.Volume, delta=1e-9 * today.Volume)
                self.assertEqual(len(zero.Faces), 10)

    def test_larger_setback_removes_more(self):
        removed = [8000.0 - round_edges(self.box, self.corner, 3.0, setback=d).Volume
                   for d in (0.0, 0.5, 2.0, 6.0)]
        self.assertEqual(removed[1:], sorted(removed[1:]))
        # a small setback's corner is about as full as the corner patch (not its limit:
        # the two patches and their curves differ in shape from the one patch)
        self.assertAlmostEqual(removed[1], removed[0], delta=0.01 * removed[0])
        self.assertGreater(removed[2], removed[0])

    def test_range_on_a_box_corner(self):
        # from 2 % of the radius up to 4 radii (G2; the edge's limit is 14 mm)
        for continuity, setbacks in (("G2", (0.05, 0.5, 4.0, 12.0)), ("G1", (0.02, 12.0))):
            for d in setbacks:
                with self.subTest(continuity=continuity, setback=d):
                    report = {}
                    solid = round_edges(self.box, self.corner, 3.0, continuity, setback=d,
                                        report=report)
                    self.assertTrue(solid.isValid())
                    self.assertEqual(len(solid.Faces), 11)
                    self.assertLessEqual(report["seams"]["gap"], GAP)
                    self.assertLessEqual(report["seams"]["angle"], ANGLE)
                    if continuity == "G2":
                        self.assertLessEqual(report["seams"]["r_dk"], R_DK)

    def test_folding_corner_refused(self):
        with self.assertRaisesRegex(RoundError, r"^Vertex\d+: the setback corner would fold "
                                    r"or dent inwards past the corner ball with a setback of "
                                    r"0.02 mm \(radius 3 mm\); try a larger one"):
            round_edges(self.box, self.corner, 3.0, "G2", setback=0.02)
        with self.assertRaisesRegex(RoundError, r"setback of 13.9 mm \(radius 3 mm\); try a "
                                    r"smaller one"):
            round_edges(self.box, self.corner, 3.0, "G2", setback=13.9)
        prism = _prism()
        with self.assertRaisesRegex(RoundError, r"setback of 2 mm \(radius 1 mm\); try a "
                                    r"smaller one"):
            round_edges(prism, corpus.every_edge(prism), 1.0, "G1", setback=2.0)

    def test_bad_values(self):
        for value in (-1.0, math.nan, math.inf, "two"):
            with self.subTest(value=value):
                with self.assertRaisesRegex(RoundError, "setback"):
                    round_edges(self.box, self.corner, 3.0, setback=value)

    def test_too_large_names_the_vertex_edge_and_limit(self):
        with self.assertRaisesRegex(RoundError, r"^Vertex\d+: setback 15 mm is longer than "
                                    r"the blend of Edge\d+ allows \(about 14 mm\)"):
            round_edges(self.box, self.corner, 3.0, setback=15.0)
        every = ["Edge%d" % (i + 1) for i in range(12)]
        with self.assertRaisesRegex(RoundError, r"allows \(about 5.5 mm\)"):
            round_edges(self.box, every, 3.0, setback=6.0)

    def test_refused_elsewhere(self):
        quarter = Part.makeCylinder(20, 10, V(0, 0, 0), V(0, 0, 1), 90)
        with self.assertRaisesRegex(RoundError, r"^Vertex\d+: setbacks need three planar "
                                    r"faces at Vertex\d+"):
            round_edges(quarter, corpus.at_vertex(quarter, V(20, 0, 10)), 2.0, setback=1.0)
        top = [n for n in corpus.at_vertex(self.box, V(20, 20, 20))
               if abs(self.box.getElement(n).BoundBox.ZMin - 20) < 1e-9]
        with self.assertRaisesRegex(RoundError, "setbacks need three planar faces.*miter"):
            round_edges(self.box, top, 3.0, setback=1.0)
        pyramid = corpus.pyramid([(0, 0), (10, 0), (10, 10), (0, 10)], V(5, 5, 8))
        apex = corpus.at_vertex(pyramid, V(5, 5, 8))
        with self.assertRaisesRegex(RoundError, "setbacks need three planar faces.*4 faces"):
            round_edges(pyramid, apex, 0.5, "G1", setback=0.5)

    def test_single_edge_unaffected(self):
        # a setback only acts where blends meet at a corner
        edge = self.corner[:1]
        self.assertEqual(geometry(round_edges(self.box, edge, 3.0, setback=2.0)),
                         geometry(round_edges(self.box, edge, 3.0)))


if __name__ == "__main__":
    unittest.main()
