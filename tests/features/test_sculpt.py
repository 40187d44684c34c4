# SPDX-License-Identifier: GPL-3.0-or-later
"""features/sculpt.py: the D-NURBS surface/curve feature in a real document.

The equilibrium is checked against an independent solve: the energy of eq. (15)
(the solver's assembled K, itself tested against quadrature in the solver's
tests) plus point springs (eq. 19, built here from the model's Jacobian), with
the held control points eliminated by hand and the linear system solved by
scipy. That reference shares no code with the feature's path through
Constraints, Simulation.add_spring and Simulation.relax.
"""

import unittest

import FreeCAD
import numpy
import Part
import scipy.sparse
import scipy.sparse.linalg

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples

from tests.support.documents import DocumentTestMixin

# Short decimals: they survive FreeCAD's 16-digit float properties exactly.
SPRINGS = ((1.5, 1.5, (50.0, 40.0, 20.0), 50.0), (0.5, 2.5, (10.0, 60.0, -8.0), 20.0))


def surface_data(shape):
    """Exact tuples of a face's poles, weights, knots, multiplicities, degrees, periodicity."""
    s = shape.Faces[0].Surface
    return (tuple(tuple((p.x, p.y, p.z) for p in row) for row in s.getPoles()),
            tuple(tuple(row) for row in s.getWeights()), tuple(s.getUKnots()),
            tuple(s.getVKnots()), tuple(s.getUMultiplicities()), tuple(s.getVMultiplicities()),
            s.UDegree, s.VDegree, s.isUPeriodic(), s.isVPeriodic())


def set_springs(obj, springs):
    obj.SpringU = [s[0] for s in springs]
    obj.SpringV = [s[1] for s in springs]
    obj.SpringTarget = [FreeCAD.Vector(*s[2]) for s in springs]
    obj.SpringStiffness = [s[3] for s in springs]


def reference_equilibrium(geometry, material, springs, held):
    """Poles (n, 3) minimising U + sum_k k/2 |s(u_k, v_k) - target_k|^2 with the control
    points ``held`` (flat indices) where they are and all weights frozen at 1."""
    model = dn.solver.Surface.from_part(geometry)
    _, _, K = dn.solver.matrices(model, dn.solver.Material(**material))
    K = scipy.sparse.csr_matrix(K).toarray()
    p = numpy.array(model.p, dtype=float)
    n = p.size // 4
    xyz = numpy.array([4 * i + c for i in range(n) for c in range(3)])
    free_points = [i for i in range(n) if i not in set(held)]
    free = numpy.array([4 * i + c for i in free_points for c in range(3)])
    fixed = numpy.setdiff1d(numpy.arange(p.size), free)
    A = K[numpy.ix_(free, free)].copy()
    b = -K[numpy.ix_(free, fixed)] @ p[fixed]
    for u, v, target, stiffness in springs:
        J = numpy.asarray(model.jacobian(u, v))  # (3, N); s = J p for a non-rational model
        Jf = J[:, free]
        A += stiffness * Jf.T @ Jf
        b += stiffness * Jf.T @ (numpy.asarray(target) - J[:, fixed] @ p[fixed])
    p[free] = numpy.linalg.solve(A, b)
    return p[xyz].reshape(n, 3)


class SculptTestCase(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.patch = self.doc.addObject("Part::Feature", "Patch")
        self.patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.doc.recompute()

    def make(self, springs=SPRINGS):
        obj = dn.makeSculpt(self.patch)
        set_springs(obj, springs)
        self.doc.recompute()
        return obj


class TestSculptSurface(SculptTestCase):

    def test_recomputes_to_a_valid_bspline_face(self):
        obj = self.make()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertTrue(obj.Shape.isValid())
        self.assertEqual(len(obj.Shape.Faces), 1)
        surface = obj.Shape.Faces[0].Surface
        self.assertIsInstance(surface, Part.BSplineSurface)
        self.assertEqual((surface.NbUPoles, surface.NbVPoles), (6, 6))
        self.assertIn("equilibrium", obj.Status)
        self.assertEqual(obj.getEditorMode("Status"), ["ReadOnly"])

    def test_springs_pull_their_points_toward_the_targets(self):
        obj = self.make()
        before, after = self.patch.Shape.Faces[0], obj.Shape.Faces[0]
        for u, v, target, _ in SPRINGS:
            target = FreeCAD.Vector(*target)
            gap_before = (before.valueAt(u, v) - target).Length
            gap_after = (after.valueAt(u, v) - target).Length
            self.assertLess(gap_after, 0.5 * gap_before, (u, v, gap_before, gap_after))

    def test_fixed_boundary_poles_do_not_move(self):
        obj = self.make()
        old = self.patch.Shape.Faces[0].Surface.getPoles()
        new = obj.Shape.Faces[0].Surface.getPoles()
        for i in range(6):
            for j in range(6):
                if i in (0, 5) or j in (0, 5):
                    self.assertEqual(tuple(new[i][j]), tuple(old[i][j]), (i, j))

    def test_equilibrium_matches_an_independent_solve(self):
        obj = self.make()
        obj.TensionU, obj.TensionV = 2.0, 0.5
        obj.RigidityUU, obj.RigidityUV, obj.RigidityVV = 0.1, 0.05, 0.2
        obj.BoundaryVMax = "Free"
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        held = [i * 6 + j for i in range(6) for j in range(6) if i in (0, 5) or j == 0]
        material = {"mass": 1.0, "damping": 1.0, "tension": (2.0, 0.5),
                    "rigidity": (0.1, 0.05, 0.2)}
        expected = reference_equilibrium(self.patch.Shape.Faces[0].Surface, material, SPRINGS,
                                         held)
        poles = obj.Shape.Faces[0].Surface.getPoles()
        got = numpy.array([[p.x, p.y, p.z] for row in poles for p in row])
        scale = numpy.abs(expected).max()
        self.assertLess(numpy.abs(got - expected).max(), 1e-8 * scale)

    def test_tangent_boundary_holds_two_rows(self):
        obj = self.make()
        for side in ("UMin", "UMax", "VMin", "VMax"):
            setattr(obj, "Boundary" + side, "Fixed with tangent")
        self.doc.recompute()
        old = self.patch.Shape.Faces[0].Surface.getPoles()
        new = obj.Shape.Faces[0].Surface.getPoles()
        for i in range(6):
            for j in range(6):
                same = tuple(new[i][j]) == tuple(old[i][j])
                self.assertEqual(same, not (1 < i < 4 and 1 < j < 4), (i, j))

    def test_editing_a_property_recomputes(self):
        obj = self.make()
        first = surface_data(obj.Shape)
        obj.SpringStiffness = [500.0, 20.0]
        self.assertIn("Touched", obj.State)
        self.doc.recompute()
        self.assertNotEqual(surface_data(obj.Shape), first)

    def test_editing_the_source_recomputes(self):
        obj = self.make()
        first = surface_data(obj.Shape)
        moved = self.patch.Shape.copy()
        moved.translate(FreeCAD.Vector(0, 0, 10))
        self.patch.Shape = moved
        self.doc.recompute()
        self.assertTrue(obj.isValid())
        self.assertNotEqual(surface_data(obj.Shape), first)
        corner = obj.Shape.Faces[0].Surface.getPole(1, 1)
        self.assertEqual((corner.x, corner.y, corner.z), (0.0, 0.0, 10.0))

    def test_save_close_reopen_recompute_gives_the_identical_shape(self):
        obj = self.make()
        obj.BoundaryUMax = "Fixed with tangent"
        obj.TensionV = 0.25
        self.doc.recompute()
        expected = surface_data(obj.Shape)
        self.save_and_reopen("sculpt.FCStd")
        reopened = self.doc.getObject("Sculpt")
        self.assertEqual(surface_data(reopened.Shape), expected)  # as saved
        reopened.touch()
        self.doc.recompute()
        self.assertTrue(reopened.isValid(), reopened.getStatusString())
        self.assertEqual(surface_data(reopened.Shape), expected)  # as recomputed
        self.assertEqual(reopened.BoundaryUMax, "Fixed with tangent")
        self.assertEqual(len(reopened.SpringU), 2)


class TestSculptCurve(SculptTestCase):

    def test_curve_from_an_edge(self):
        arc = self.doc.addObject("Part::Feature", "Arc")
        arc.Shape = samples.sample_shape("arc_curve.brep")
        obj = dn.makeSculpt(arc)
        obj.SpringU, obj.SpringTarget, obj.SpringStiffness = [2.0], [FreeCAD.Vector(60, 0, 90)], [80.0]
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        curve = obj.Shape.Edges[0].Curve
        self.assertIsInstance(curve, Part.BSplineCurve)
        self.assertEqual(list(obj.Source[1]), ["Edge1"])
        self.assertEqual(obj.getEditorMode("SpringV"), ["Hidden"])
        before = (arc.Shape.Edges[0].valueAt(2.0) - FreeCAD.Vector(60, 0, 90)).Length
        after = (obj.Shape.Edges[0].valueAt(2.0) - FreeCAD.Vector(60, 0, 90)).Length
        self.assertLess(after, 0.5 * before)
        old = arc.Shape.Edges[0].Curve.getPoles()
        new = curve.getPoles()
        self.assertEqual((tuple(new[0]), tuple(new[-1])), (tuple(old[0]), tuple(old[-1])))


class TestSculptBadInput(SculptTestCase):

    def test_source_without_a_bspline_face(self):
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        obj = dn.makeSculpt(box, "Face1")
        self.assert_fails_with(obj, "Box.Face1 is a Plane", "B-spline")

    def test_source_with_several_faces_needs_a_name(self):
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        with self.assertRaises(ValueError) as caught:
            dn.makeSculpt(box)
        self.assertIn("say which one", str(caught.exception))

    def test_trimmed_face(self):
        surface = self.patch.Shape.Faces[0].Surface
        half = self.doc.addObject("Part::Feature", "Half")
        half.Shape = surface.toShape(0.0, 1.5, 0.0, 3.0)
        obj = dn.makeSculpt(half)
        self.assert_fails_with(obj, "Half.Face1 is trimmed", "untrimmed")

    def test_missing_sub_element(self):
        obj = self.make()
        obj.Source = (self.patch, ["Face9"])
        self.assert_fails_with(obj, "Patch has no Face9")

    def test_negative_mass(self):
        obj = self.make()
        good = surface_data(obj.Shape)
        obj.Mass = -1.0
        self.assert_fails_with(obj, "Mass must be > 0", "-1")
        self.assertEqual(surface_data(obj.Shape), good)  # the last good shape stays

    def test_spring_outside_the_domain(self):
        obj = self.make()
        obj.SpringU = [1.5, 3.5]
        self.assert_fails_with(obj, "spring 2 at (u=3.5, v=2.5) lies outside",
                               "u in [0, 3], v in [0, 3]")

    def test_spring_lists_of_different_lengths(self):
        obj = self.make()
        obj.SpringStiffness = [10.0]
        self.assert_fails_with(obj, "one entry per spring", "SpringStiffness has 1")

    def test_no_tension_and_no_rigidity(self):
        obj = self.make()
        for name in ("TensionU", "TensionV", "RigidityUU", "RigidityUV", "RigidityVV"):
            setattr(obj, name, 0.0)
        self.assert_fails_with(obj, "at least one of")

    def test_fixing_the_input_recovers(self):
        obj = self.make()
        obj.Mass = -1.0
        self.doc.recompute()
        obj.Mass = 2.0
        self.doc.recompute()
        self.assertTrue(obj.isValid())
        self.assertTrue(obj.Status.startswith("equilibrium"))


if __name__ == "__main__":
    unittest.main()
