# SPDX-License-Identifier: GPL-3.0-or-later
"""The physics of trimmed D-NURBS (§7.2): the energy is eq. (15) over the material
inside the trim only, converges as the adaptive quadrature refines, and control
points whose support lies wholly outside take no part.

The reference energy (tests/geometry/trim_reference.py) integrates eq. (15) over
the exact regions (circles, a triangle) with scipy, independently of DNurbs.
"""
import math
import unittest

import numpy as np

import FreeCAD
import Part

import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry.trim import TrimmedModel

from tests.geometry import trim_reference as ref

V2 = FreeCAD.Base.Vector2d
TENSION, RIGIDITY = (1.0, 2.0), (0.3, 0.5, 0.7)
N, P = 7, 3  # poles per side, degree: 4 x 4 elements on [0, 1]^2


def waved_model():
    poles, knots = ref.waved_poles(N, P)
    return S.Surface(poles, np.ones((N, N)), knots, knots, P, P), poles, knots


def annulus_loops():
    return [Part.Geom2d.Circle2d(V2(0.5, 0.5), 0.4), Part.Geom2d.Circle2d(V2(0.5, 0.5), 0.2)]


TRIANGLE = ((0.1, 0.1), (0.9, 0.2), (0.3, 0.85))


def triangle_loops():
    return [[Part.Geom2d.Line2dSegment(V2(*TRIANGLE[k]), V2(*TRIANGLE[(k + 1) % 3])) for k in range(3)]]


def simulated_energy(model, loops, **options):
    options.setdefault("ghost", 0.0)  # the paper's zero density outside
    trim = TrimmedModel(model, loops, **options)
    sim = trim.simulation(S.Material(tension=TENSION, rigidity=RIGIDITY))
    return sim.energy()["potential"]


@unittest.skipUnless(S.available(), "solver not built")
class TrimmedEnergyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model, poles, knots = waved_model()
        surface = ref.Surface(poles, knots, P)
        spans = np.unique(knots)
        cls.reference = {
            "annulus": ref.energy(surface, ref.Annulus((0.5, 0.5), 0.4, 0.2), spans, TENSION, RIGIDITY),
            "triangle": ref.energy(surface, ref.Polygon(TRIANGLE), spans, TENSION, RIGIDITY),
        }
        cls.loops = {"annulus": annulus_loops, "triangle": triangle_loops}

    def relative_error(self, name, **options):
        energy = simulated_energy(self.model, self.loops[name](), **options)
        return abs(energy - self.reference[name]) / self.reference[name]

    def test_energy_is_the_integral_over_the_inside_only(self):
        whole = simulated_energy(self.model, [np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])])
        for name in ("annulus", "triangle"):
            with self.subTest(name):
                self.assertLess(self.reference[name], 0.8 * whole)  # the outside really is left out
                self.assertLess(self.relative_error(name), 1e-6)

    def test_energy_converges_as_the_loops_polygons_refine(self):
        errors = [self.relative_error("annulus", tolerance=t) for t in (1e-4, 1e-6, 1e-8)]
        self.assertLess(errors[1], errors[0] / 20.0)
        self.assertLess(errors[2], max(errors[1] / 20.0, 1e-10))

    def test_the_papers_point_rule_converges_with_subdivision(self):
        # §7.2 keeps the Gauss points inside and accepts the error; subdividing
        # the cut elements makes it converge (first order, not monotone).
        errors = [self.relative_error("annulus", leaf="points", depth=d) for d in (0, 2, 4, 6)]
        self.assertGreater(errors[0], 1e-4)
        self.assertLess(max(errors[2:]), errors[0] / 10.0)
        self.assertLess(errors[3], 1e-4)

    def test_the_ghost_material_adds_only_its_share(self):
        # The default ghost: 1e-6 x the densities on the outside part of cut elements.
        whole = simulated_energy(self.model, [np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])])
        error = self.relative_error("annulus", ghost=1e-6)
        self.assertLess(error, 1e-6 * whole / self.reference["annulus"] + 1e-6)
        self.assertGreater(error, 1e-9)

    def test_triangle_is_exact_with_slices_and_triangles(self):
        for leaf in ("slices", "triangles"):
            with self.subTest(leaf):
                self.assertLess(self.relative_error("triangle", leaf=leaf, depth=0), 1e-10)


def small_annulus():
    """An 8 x 8 bicubic patch (5 x 5 elements) trimmed to a small annulus: the corner
    elements and the control points that only they carry lie outside."""
    poles, knots = ref.waved_poles(8, 3, seed=11)
    model = S.Surface(poles, np.ones((8, 8)), knots, knots, 3, 3)
    loops = [Part.Geom2d.Circle2d(V2(0.5, 0.5), 0.33), Part.Geom2d.Circle2d(V2(0.5, 0.5), 0.12)]
    return model, loops


def relaxed(model, loops, held):
    trim = TrimmedModel(model, loops)
    c = trim.constraints()
    c.fix(held)
    sim = trim.simulation(S.Material(tension=(1.0, 1.0), rigidity=(0.05, 0.05, 0.05)), c)
    sim.add_spring(0.5, 0.75, (0.5, 0.75, 0.4), 20.0)
    report = sim.relax()
    return trim, sim, report


@unittest.skipUnless(S.available(), "solver not built")
class OutsideControlPointsTest(unittest.TestCase):
    def setUp(self):
        self.model, self.loops = small_annulus()
        trim = TrimmedModel(self.model, self.loops)
        self.outside, self.active = trim.outside, trim.active
        # hold the active control points nearest the outer circle (a ring of the net)
        g = self.model.poles.reshape(-1, 3)[:, :2]
        ring = np.abs(np.hypot(g[:, 0] - 0.5, g[:, 1] - 0.5) - 0.42) < 0.08
        self.held = np.intersect1d(np.flatnonzero(ring), self.active)

    def test_some_control_points_lie_outside(self):
        self.assertEqual(sorted(self.outside), [0, 7, 56, 63])  # the net's four corners

    def test_outside_control_points_have_no_stiffness_and_are_not_unknowns(self):
        trim = TrimmedModel(self.model, self.loops)
        sim = trim.simulation(S.Material(tension=(1.0, 1.0), rigidity=(0.05, 0.05, 0.05)))
        K = sim.matrix("K").tocsr()
        rows = np.abs(K).sum(axis=1).A.ravel().reshape(-1, 4)[:, :3].sum(axis=1)
        self.assertTrue(np.all(rows[self.outside] == 0.0))
        self.assertTrue(np.all(rows[self.active] > 0.0))
        free = set(np.asarray(sim.reduction["free"]).tolist())
        for i in self.outside:
            self.assertFalse(free & {4 * i, 4 * i + 1, 4 * i + 2})

    def test_moving_an_outside_control_point_changes_nothing(self):
        trim, sim, report = relaxed(self.model, self.loops, self.held)
        self.assertTrue(report["converged"])
        moved = self.model.copy()
        p = moved.p
        for i in self.outside:
            p[4 * i:4 * i + 3] += (0.3, -0.2, 5.0)
        moved.p = p
        trim2, sim2, report2 = relaxed(moved, self.loops, self.held)
        a, b = sim.model.p.reshape(-1, 4), sim2.model.p.reshape(-1, 4)
        np.testing.assert_allclose(a[self.active], b[self.active], rtol=0, atol=1e-12)
        self.assertAlmostEqual(sim.energy()["potential"], sim2.energy()["potential"], delta=1e-12)
        face, face2 = trim.face(sim.model), trim2.face(sim2.model)
        self.assertTrue(face.isValid() and face2.isValid())
        # The faces' boundaries coincide. (Not face.Area: OpenCASCADE integrates a face's
        # area in strips that reach the surface's domain boundary, through the trimmed-away
        # part, so its quadrature error there shows: 1e-4 here.)
        for e1, e2 in zip(face.Edges, face2.Edges):
            for t in np.linspace(e1.FirstParameter, e1.LastParameter, 7):
                self.assertLess((e1.valueAt(t) - e2.valueAt(t)).Length, 1e-9)
        for r in np.linspace(0.13, 0.32, 5):
            for t in np.linspace(0, 2 * math.pi, 7):
                u, v = 0.5 + r * math.cos(t), 0.5 + r * math.sin(t)
                self.assertLess(np.linalg.norm(sim.model.evaluate(u, v) - sim2.model.evaluate(u, v)), 1e-12)

    def test_relaxing_without_holding_the_outside_is_refused_or_singular(self):
        # The reason for holding them: their coordinates do not appear in the energy.
        trim = TrimmedModel(self.model, self.loops)
        from DNurbsWorkbench import solver
        c = solver.Constraints(self.model).fix(self.held)
        sim = trim.simulation(S.Material(tension=(1.0, 1.0), rigidity=(0.05, 0.05, 0.05)), c)
        K = sim.matrix("K").toarray()
        free = [d for d in range(K.shape[0]) if d % 4 != 3 and d // 4 not in set(self.held)]
        Kf = K[np.ix_(free, free)]
        self.assertLess(np.linalg.matrix_rank(Kf), len(free))


if __name__ == "__main__":
    unittest.main()
