# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/sculpt_session.py: the sculpt mode's simulation, without mouse or timer:
springs queued between steps, a step in a worker thread, and what OK would keep."""

import concurrent.futures
import unittest

import numpy as np
import FreeCAD

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples, solver
from DNurbsWorkbench.gui.sculpt_session import SculptSession, SculptSessionError

from tests.support.documents import DocumentTestMixin


class SessionTestCase(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        patch = self.doc.addObject("Part::Feature", "Patch")
        patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.obj = dn.makeSculpt(patch)
        self.obj.SpringU, self.obj.SpringV = [1.0], [2.0]
        self.obj.SpringTarget = [FreeCAD.Vector(30.0, 50.0, 20.0)]
        self.obj.SpringStiffness = [50.0]
        self.doc.recompute()
        self.assertTrue(self.obj.isValid(), self.obj.getStatusString())

    def session(self, **options):
        return SculptSession(self.obj, solver, **options)


class TestStart(SessionTestCase):

    def test_starts_at_the_features_equilibrium_at_rest(self):
        session = self.session()
        shown = solver.Surface.from_part(self.obj.Shape.Faces[0].Surface)
        np.testing.assert_array_equal(session.p, shown.p)
        before = session.p
        for _ in range(5):
            session.step()
        # Same equilibrium (degree + 1 Gauss points are exact for this B-spline).
        self.assertLess(np.abs(session.p - before).max(), 1e-7)

    def test_the_features_springs_are_pinned_springs(self):
        session = self.session()
        self.assertEqual(len(session.springs), 1)
        spring = session.springs[0]
        self.assertEqual((spring.u, spring.v, spring.stiffness), (1.0, 2.0, 50.0))
        self.assertTrue(spring.pinned)
        self.assertEqual(session.assignments()["SpringTarget"], [(30.0, 50.0, 20.0)])

    def test_curve_feature_is_refused(self):
        arc = self.doc.addObject("Part::Feature", "Arc")
        arc.Shape = samples.sample_shape("arc_curve.brep")
        curve = dn.makeSculpt(arc)
        with self.assertRaises(SculptSessionError) as caught:
            SculptSession(curve, solver)
        self.assertIn("sculpting works on surfaces", str(caught.exception))

    def test_invalid_feature_is_refused_with_its_reason(self):
        self.obj.Mass = -1.0
        self.doc.recompute()
        with self.assertRaises(ValueError) as caught:
            self.session()
        self.assertIn("Mass must be > 0", str(caught.exception))


class TestSprings(SessionTestCase):

    def spring_energy(self, session):
        return session.applied().energy()["springs"]

    def test_a_dragged_spring_pulls_and_a_released_one_is_gone(self):
        session = self.session()
        session.clear_pinned()
        self.assertEqual(self.spring_energy(session), 0.0)
        spring = session.grab(1.5, 1.5)
        session.drag(spring.target + [0.0, 0.0, 10.0])
        # Hooke: k/2 |s(u, v) - target|^2 (eq. 19) with the 10 mm gap.
        self.assertAlmostEqual(self.spring_energy(session), 0.5 * 100.0 * 100.0, places=6)
        session.release(pin=False)
        self.assertEqual(self.spring_energy(session), 0.0)
        self.assertEqual(session.assignments()["SpringU"], [])

    def test_changes_queued_across_a_rebuild_keep_one_spring_each(self):
        session = self.session()
        session.clear_pinned()
        spring = session.grab(1.5, 1.5)
        session.set_weights("dynamic")     # a new simulation, queued after the grab
        session.drag(spring.target + [0.0, 0.0, 4.0])
        self.assertAlmostEqual(self.spring_energy(session), 0.5 * 100.0 * 16.0, places=6)
        session.set_weights("frozen")
        session.release(pin=False)         # removed from the simulation it is in now
        self.assertEqual(self.spring_energy(session), 0.0)

    def test_pinned_springs_are_what_ok_keeps(self):
        session = self.session()
        held = session.grab(2.0, 1.0)
        session.drag((60.0, 20.0, 15.0))
        session.release(pin=True)
        session.grab(0.5, 0.5)  # held, not pinned when OK is pressed: not kept
        kept = session.assignments()
        self.assertEqual(kept["SpringU"], [1.0, held.u])
        self.assertEqual(kept["SpringV"], [2.0, held.v])
        self.assertEqual(kept["SpringTarget"], [(30.0, 50.0, 20.0), (60.0, 20.0, 15.0)])
        self.assertEqual(kept["SpringStiffness"], [50.0, 100.0])

    def test_stiffness_applies_to_the_held_spring(self):
        session = self.session()
        session.clear_pinned()
        spring = session.grab(1.5, 1.5)
        session.drag(spring.target + [0.0, 0.0, 2.0])
        session.set_stiffness(400.0)
        self.assertAlmostEqual(self.spring_energy(session), 0.5 * 400.0 * 4.0, places=6)
        with self.assertRaises(ValueError):
            session.set_stiffness(0.0)


class TestStepping(SessionTestCase):

    def test_worker_thread_step_equals_a_step_in_this_thread(self):
        a, b = self.session(), self.session()
        for session in (a, b):
            spring = session.grab(1.5, 1.5)
            session.drag(spring.target + [0.0, 0.0, 10.0])
        with concurrent.futures.ThreadPoolExecutor(max_workers=1) as executor:
            for _ in range(3):
                self.assertTrue(a.start_step(executor))
                self.assertFalse(a.start_step(executor))  # one at a time
                a.finish_step()
                b.step()
        np.testing.assert_array_equal(a.p, b.p)
        self.assertGreater(np.abs(a.p - a.surface.p).max(), 1e-3)

    def test_snapshot_stays_while_a_step_runs(self):
        session = self.session()
        before = session.p
        with concurrent.futures.ThreadPoolExecutor(max_workers=1) as executor:
            spring = session.grab(1.5, 1.5)
            session.drag(spring.target + [0.0, 0.0, 10.0])
            session.start_step(executor)
            np.testing.assert_array_equal(session.p, before)  # the GUI's view of it
            session.finish_step()
        self.assertGreater(np.abs(session.p - before).max(), 1e-3)

    def test_material_changes_are_checked_like_the_features(self):
        session = self.session()
        with self.assertRaises(ValueError):
            session.set_material(mass=0.0)
        with self.assertRaises(ValueError):
            session.set_material(tension=(0.0, 0.0), rigidity=(0.0, 0.0, 0.0))
        session.set_material(mass=2.0, rigidity=(0.1, 0.0, 0.1))
        core = session.applied()._sim.material(0)
        self.assertEqual(core.mass, 2.0)
        self.assertEqual(list(core.rigidity)[:3], [0.1, 0.0, 0.1])


if __name__ == "__main__":
    unittest.main()
