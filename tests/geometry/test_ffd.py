# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/ffd.py: physics-based free-form deformation of real OCCT shapes.

References, none of them the code under test: the deformed volume evaluated
point by point by the solver (solver.Volume.evaluate, itself tested against a
Cox-de Boor triple sum) at lattice coordinates computed here; the lattice
equilibrium against a dense solve of K and the springs' Jacobians with the held
control points eliminated by hand; OCCT's own shape checks (isValid, volumes,
distToShape) on the output.
"""

import math
import unittest

import FreeCAD
import Mesh
import numpy as np
import Part

import DNurbsWorkbench as dn
import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry.ffd import FFDError, FFDFailure

V = FreeCAD.Vector


def placed_cylinder():
    c = Part.makeCylinder(2.0, 6.0)
    c.Placement = FreeCAD.Placement(V(1, 2, 3), FreeCAD.Rotation(30, 20, 10))
    return c


def corpus():
    """(name, shape): primitives, booleans, fillets, a located shape."""
    box = Part.makeBox(10, 8, 6)
    return [
        ("box", box),
        ("cylinder", Part.makeCylinder(3, 10)),
        ("sphere", Part.makeSphere(4)),
        ("torus", Part.makeTorus(5, 1.5)),
        ("box fused with a cylinder", Part.makeBox(10, 10, 10).fuse(Part.makeCylinder(3, 15, V(5, 5, 0)))),
        ("filleted box", box.makeFillet(1.5, box.Edges[:4])),
        ("placed cylinder", placed_cylinder()),
    ]


def bounds(shape):
    bb = shape.BoundBox
    return np.array([bb.XMin, bb.YMin, bb.ZMin]), np.array([bb.XMax, bb.YMax, bb.ZMax])


def top_pull(shape, rise=0.3, stiffness=100.0):
    """A spring at the centre of the top of the bounding box, pulled straight up."""
    lo, hi = bounds(shape)
    top = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2]])
    return [(top, top + [0.0, 0.0, rise * (hi[2] - lo[2])], stiffness)]


def reference_map(report):
    """x -> V(u(x)) evaluated by the solver, the deformed volume of the report."""
    v = report["volume"]
    vol = S.Volume(v["poles"], np.ones(v["poles"].shape[:3]), *v["knots"], *v["degrees"])
    corner, length = v["corner"], v["length"]
    return lambda p: vol.evaluate(*((np.asarray(p, float) - corner) / length))


def face_samples(face, n=7):
    """(u, v) in the face (not only its parameter rectangle) and the points there."""
    u0, u1, v0, v1 = face.ParameterRange
    out = []
    for u in np.linspace(u0, u1, n + 2)[1:-1]:
        for v in np.linspace(v0, v1, n + 2)[1:-1]:
            if face.isPartOfDomain(u, v):
                out.append(((u, v), np.array(face.valueAt(u, v))))
    return out


def vertices(shape):
    return np.array([[v.X, v.Y, v.Z] for v in shape.Vertexes])


class NoForceTest(unittest.TestCase):

    def test_output_equals_input(self):
        for name, shape in corpus():
            for fix in ((), ("zmin",), ("xmin", "ymax")):
                report = {}
                out = dn.ffd(shape, fix=fix, report=report)
                self.assertTrue(out.isValid(), name)
                self.assertEqual(out.ShapeType, shape.ShapeType, name)
                self.assertEqual(len(out.Faces), len(shape.Faces), name)
                np.testing.assert_allclose(vertices(out), vertices(shape), atol=1e-9, err_msg=name)
                self.assertTrue(report["affine"], name)
                self.assertAlmostEqual(out.Volume, shape.Volume, delta=1e-9 * shape.Volume)


class PullTest(unittest.TestCase):
    """Hold zmin, pull the middle of the top up."""

    def test_top_rises_and_bottom_stays(self):
        box = Part.makeBox(10, 8, 6)
        springs = top_pull(box)
        report = {}
        out = dn.ffd(box, springs=springs, fix=("zmin",), report=report)
        self.assertTrue(out.isValid())
        self.assertFalse(report["affine"])
        lo, hi = bounds(out)
        self.assertGreater(hi[2], 6.0 + 0.25 * 6.0 * 0.9)  # the spring lifted the top by most of 1.8
        # the bottom: its vertices to 1e-9, and the whole bottom face on z = 0
        for v_in, v_out in zip(box.Vertexes, out.Vertexes):
            if abs(v_in.Z) < 1e-12:
                self.assertLess((v_in.Point - v_out.Point).Length, 1e-9)
        bottom = [f for f in out.Faces if abs(f.CenterOfMass.z) < 1e-6]
        self.assertEqual(len(bottom), 1)
        for _, p in face_samples(bottom[0]):
            self.assertLess(abs(p[2]), 1e-9)
        self.assertAlmostEqual(bottom[0].Area, 80.0, delta=1e-6)
        # the top centre went where the deformed volume takes it
        F = reference_map(report)
        target = F(springs[0][0])
        self.assertGreater(target[2], 7.5)
        self.assertLess(out.distToShape(Part.Vertex(V(*target)))[0], report["tolerance"])
        # a solid that gained volume, no folding
        self.assertGreater(out.Volume, box.Volume)
        self.assertGreater(report["jacobian"][0], 0)

    def test_every_corpus_shape_stays_valid_with_the_same_topology(self):
        for name, shape in corpus():
            report = {}
            out = dn.ffd(shape, springs=top_pull(shape), fix=("zmin",), report=report)
            self.assertTrue(out.isValid(), name)
            for what in ("Solids", "Shells", "Faces", "Edges", "Vertexes"):
                self.assertEqual(len(getattr(out, what)), len(getattr(shape, what)), "%s: %s" % (name, what))
            for solid in out.Solids:
                self.assertGreater(solid.Volume, 0, name)  # outward orientation kept
            self.assertLessEqual(report["deviation"], report["tolerance"], name)

    def test_achieved_deviation_measured_independently(self):
        # Points on every input face, mapped by the solver's volume, against the
        # output face at the same parameters (the output keeps the parametrization
        # of the input converted to NURBS) and against the output shape.
        for name, shape in corpus():
            for tolerance in (None, 2e-4):
                report = {}
                out = dn.ffd(shape, springs=top_pull(shape), fix=("zmin",), tolerance=tolerance, report=report)
                F = reference_map(report)
                tol = report["tolerance"]
                worst = 0.0
                for face_in, face_out in zip(shape.toNurbs().Faces, out.Faces):
                    for (u, v), p in face_samples(face_in):
                        exact = F(p)
                        worst = max(worst, np.linalg.norm(np.array(face_out.valueAt(u, v)) - exact))
                self.assertLessEqual(worst, tol, "%s: %.3g > %.3g" % (name, worst, tol))
                for edge_in, edge_out in zip(shape.toNurbs().Edges, out.Edges):
                    if edge_in.Degenerated:
                        continue
                    for t in np.linspace(edge_in.FirstParameter, edge_in.LastParameter, 13):
                        gap = np.linalg.norm(np.array(edge_out.valueAt(t)) - F(np.array(edge_in.valueAt(t))))
                        self.assertLessEqual(gap, tol, "%s edge: %.3g" % (name, gap))
                for v_in, v_out in zip(shape.Vertexes, out.Vertexes):
                    np.testing.assert_allclose(np.array(v_out.Point), F(np.array(v_in.Point)), atol=1e-9)

    def test_lattice_equilibrium_against_an_independent_solve(self):
        # min ½ (p - p0)ᵀ K (p - p0) + Σ k/2 |s(u_k) - target_k|² with the zmin face held.
        box = Part.makeBox(10, 8, 6)
        springs = top_pull(box) + [(np.array([9.0, 1.0, 3.0]), np.array([11.0, 0.0, 3.5]), 20.0)]
        material = dict(tension=(1.0, 0.5, 2.0), rigidity=(0.1, 0.2, 0.3, 0.1, 0.2, 0.3))
        report = {}
        dn.ffd(box, springs=springs, fix=("zmin",), report=report, **material)
        v = report["volume"]
        counts = v["rest_poles"].shape[:3]
        rest = S.Volume(v["rest_poles"], np.ones(counts), *v["knots"], *v["degrees"])
        _, _, K = S.matrices(rest, S.Material(**material), weights="frozen")
        K = K.toarray()
        held = {(i * counts[1] + j) * counts[2] for i in range(counts[0]) for j in range(counts[1])}
        free = np.array([4 * c + x for c in range(rest.ncp) if c not in held for x in range(3)])
        A, b = K[np.ix_(free, free)].copy(), np.zeros(free.size)
        for point, target, k in springs:
            u = (point - v["corner"]) / v["length"]
            J = rest.jacobian(*u)[:, free]
            A += k * J.T @ J
            b += k * J.T @ (target - rest.evaluate(*u))
        p = rest.p
        p[free] += np.linalg.solve(A, b)
        np.testing.assert_allclose(p.reshape(-1, 4)[:, :3], v["poles"].reshape(-1, 3), atol=1e-10)

    def test_motion_approaches_the_equilibrium(self):
        # From rest, a few implicit steps move the top part of the way; many reach it.
        box = Part.makeBox(10, 8, 6)
        springs = top_pull(box)
        heights = []
        for steps in (3, 30, 400, 0):
            report = {}
            dn.ffd(box, springs=springs, fix=("zmin",), steps=steps, dt=0.05, mass=1.0, damping=20.0,
                   report=report)
            heights.append(reference_map(report)(springs[0][0])[2])
        early, later, late, equilibrium = heights
        self.assertLess(6.0, early)
        self.assertLess(early, later)
        self.assertLess(abs(later - equilibrium), 0.5 * abs(early - equilibrium))
        self.assertAlmostEqual(late, equilibrium, delta=1e-6)


class RigidTranslationTest(unittest.TestCase):

    def test_springs_with_one_offset_translate_the_shape_exactly(self):
        offset = np.array([2.5, -1.0, 0.75])
        for name, shape in corpus():
            lo, hi = bounds(shape)
            points = [lo + f * (hi - lo) for f in (0.2, 0.5, 0.9)]
            report = {}
            out = dn.ffd(shape, springs=[(p, p + offset, 50.0) for p in points], report=report)
            self.assertTrue(report["affine"], name)
            self.assertTrue(out.isValid(), name)
            np.testing.assert_allclose(vertices(out), vertices(shape) + offset, atol=1e-9, err_msg=name)
            # the lattice itself moved rigidly
            v = report["volume"]
            np.testing.assert_allclose(v["poles"] - v["rest_poles"], np.broadcast_to(offset, v["poles"].shape),
                                       atol=1e-9)
            for face in shape.Faces:
                for _, p in face_samples(face, 3):
                    self.assertLess(out.distToShape(Part.Vertex(V(*(p + offset))))[0], 1e-9, name)

    def test_uniform_stretch_is_applied_exactly(self):
        # A trilinear lattice (one element) with xmin held: symmetric springs at the
        # corners of the box's xmax face move the four free poles alike, a uniform
        # stretch along x, which is affine and applied exactly.
        box = Part.makeBox(10, 8, 6)
        springs = [(np.array([10.0, y, z]), np.array([12.0, y, z]), 1.0) for y in (0.0, 8.0) for z in (0.0, 6.0)]
        report = {}
        out = dn.ffd(box, springs=springs, fix=("xmin",), lattice=(2, 2, 2), degree=(1, 1, 1), report=report)
        self.assertTrue(report["affine"])
        lo, hi = bounds(out)
        self.assertAlmostEqual(lo[0], 0.0, delta=1e-9)
        self.assertGreater(hi[0], 10.5)
        self.assertAlmostEqual(out.Volume, box.Volume * hi[0] / 10.0, delta=1e-6)


class MeshTest(unittest.TestCase):

    def test_vertices_map_one_by_one(self):
        mesh = Mesh.Mesh(Part.makeSphere(3).tessellate(0.3))
        report = {}
        out = dn.ffd(mesh, springs=[((0, 0, 3), (0, 0, 4.5), 50.0)], fix=("zmin",), report=report)
        F = reference_map(report)
        pts_in, facets_in = mesh.Topology
        pts_out, facets_out = out.Topology
        self.assertEqual(list(facets_in), list(facets_out))
        for a, b in zip(pts_in, pts_out):
            np.testing.assert_allclose(np.array(b), F(np.array(a)), atol=1e-10)
        self.assertTrue(out.isSolid())


class BadInputTest(unittest.TestCase):

    def assertRefused(self, words, **kwargs):
        args = dict(shape=Part.makeBox(10, 8, 6))
        args.update(kwargs)
        with self.assertRaises(FFDError) as ctx:
            dn.ffd(**args)
        self.assertIsInstance(ctx.exception, ValueError)
        for word in words:
            self.assertIn(word, str(ctx.exception))

    def test_each_bad_argument_is_named(self):
        good_spring = [((5, 4, 6), (5, 4, 8), 10.0)]
        self.assertRefused(["lattice", "positive"], lattice=(0, 4, 4))
        self.assertRefused(["lattice", "positive"], lattice=(4, -2, 4))
        self.assertRefused(["lattice", "degree 2"], lattice=(2, 4, 4))
        self.assertRefused(["lattice", "three integers"], lattice=(4, 4))
        self.assertRefused(["degree", "1..3"], degree=(2, 4, 2))
        self.assertRefused(["degree", "1..3"], degree=0)
        self.assertRefused(["spring 1 target", "NaN"], springs=[((5, 4, 6), (5, math.nan, 8), 10.0)])
        self.assertRefused(["spring 2: point (50, 4, 6)", "outside", "x in [-0.5, 10.5]"], springs=good_spring + [((50, 4, 6), (5, 4, 8), 1.0)])
        self.assertRefused(["spring 1 stiffness"], springs=[((5, 4, 6), (5, 4, 8), -1.0)])
        self.assertRefused(["spring 1", "(point, target, stiffness)"], springs=[((5, 4, 6), (5, 4, 8))])
        self.assertRefused(["unknown face 'top'", "zmin"], fix=("top",))
        self.assertRefused(["fix: point 1", "outside"], fix=((100, 0, 0),))
        self.assertRefused(["tolerance"], tolerance=0.0)
        self.assertRefused(["tolerance", "precision"], tolerance=1e-9)
        self.assertRefused(["steps"], steps=-1)
        self.assertRefused(["unknown option", "'stiffnes'"], stiffnes=3)
        self.assertRefused(["rigidity", "6"], rigidity=(1, 2))
        self.assertRefused(["no stiffness"], tension=0.0, rigidity=0.0)
        self.assertRefused(["mass"], mass=0.0)
        self.assertRefused(["Part.Shape or a Mesh.Mesh"], shape="box")
        self.assertRefused(["empty"], shape=Part.Shape())
        self.assertRefused(["flat along z"], shape=Part.makePlane(5, 5), fix=("zmin", "zmax"))

    def test_folding_is_refused(self):
        box = Part.makeBox(10, 8, 6)
        with self.assertRaises(FFDFailure) as ctx:
            dn.ffd(box, springs=[((5, 4, 6), (5, 4, -20), 1e4)], fix=("zmin",), rigidity=0.0)
        self.assertIn("folds", str(ctx.exception))

    def test_unreachable_tolerance_is_reported(self):
        sphere = Part.makeSphere(4)
        with self.assertRaises(FFDFailure) as ctx:
            dn.ffd(sphere, springs=top_pull(sphere), fix=("zmin",), tolerance=1e-7)
        self.assertIn("cannot be approximated within 1e-07 mm", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
