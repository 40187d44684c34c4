# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/sculpt_mode.py (DNurbs_Sculpt) in the FreeCAD window, driven by synthetic mouse
events sent to the 3D view: press, drag, release; the panel's sliders; OK, Cancel, Esc,
undo; the timer stopping whichever way the mode ends."""

import time
import unittest
from unittest import mock

import numpy as np
import FreeCAD
import FreeCADGui
from PySide2 import QtCore

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples, solver
from DNurbsWorkbench.gui import sculpt_gestures as gestures
from DNurbsWorkbench.gui.sculpt_mode import SculptMode

from tests.support.documents import DocumentTestMixin
from tests.support.gui import activate_workbench, process_events

COMMAND = "DNurbs_Sculpt"
MIDDLE = (1.5, 1.5)  # of the sample's parameter domain [0, 3] x [0, 3]


def run_events(seconds):
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        process_events()
        time.sleep(0.002)


def wait_until(condition, timeout=20.0):
    """Process events until condition() holds; returns its last value."""
    end = time.perf_counter() + timeout
    while not condition() and time.perf_counter() < end:
        process_events()
        time.sleep(0.002)
    return condition()


def wait_steps(mode, count, timeout=60.0):
    """Let the mode's timer take ``count`` more time steps."""
    target = mode.frames_shown + count
    return wait_until(lambda: mode.frames_shown >= target, timeout)


def poles_of(obj):
    surface = obj.Shape.Faces[0].Surface
    return np.array([[tuple(p) for p in row] for row in surface.getPoles()])


class SculptModeTestCase(DocumentTestMixin, unittest.TestCase):
    """A D-NURBS surface on the wavy sample, its u sides fixed, v sides free."""

    weights = "frozen"

    def setUp(self):
        activate_workbench()
        super().setUp()
        patch = self.doc.addObject("Part::Feature", "Patch")
        patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.obj = dn.makeSculpt(patch)
        self.obj.BoundaryVMin = self.obj.BoundaryVMax = "Free"
        self.doc.recompute()
        self.assertTrue(self.obj.isValid(), self.obj.getStatusString())
        self.view = FreeCADGui.getDocument(self.doc.Name).ActiveView
        self.view.viewIsometric()
        self.view.fitAll()
        process_events()
        self.poles_before = poles_of(self.obj)
        self.mode = None
        self.addCleanup(self.leave)

    def leave(self):
        if self.mode is not None:
            self.mode.reject()
        if FreeCADGui.Control.activeDialog():
            FreeCADGui.Control.closeDialog()
        process_events()

    def enter(self, weights=None):
        self.mode = SculptMode(self.obj, weights=weights or self.weights)
        self.mode.show()
        process_events()
        return self.mode

    def screen_of(self, u, v):
        """Qt position in the viewport of the surface point (u, v) as the mode shows it."""
        point = self.mode.session.model.evaluate(u, v)
        return gestures.qt_position(self.view, self.mode.interaction.screen_position(point))

    def drag(self, start, offsets, modifiers=QtCore.Qt.NoModifier, press=True):
        """Press at ``start`` (unless ``press`` is False: already pressed), move through
        start + each offset (pixels), keep holding."""
        if press:
            gestures.press(self.view, start, modifiers)
            process_events()
        for dx, dy in offsets:
            gestures.move(self.view, start + QtCore.QPointF(dx, dy), modifiers)
            run_events(0.02)
        return start + QtCore.QPointF(*offsets[-1])


class TestCommand(SculptModeTestCase):

    def test_command_enters_the_mode_on_the_selected_feature(self):
        FreeCADGui.Selection.addSelection(self.doc.Name, self.obj.Name)
        FreeCADGui.runCommand(COMMAND)
        process_events()
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.obj.ViewObject.Visibility)  # the live mesh stands in for it
        FreeCADGui.Control.closeDialog()
        process_events()
        self.assertTrue(self.obj.ViewObject.Visibility)

    def refusal(self, selected_name):
        """What DNurbs_Sculpt says when ``selected_name`` is selected (no mode opens)."""
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(self.doc.Name, selected_name)
        with mock.patch("DNurbsWorkbench.gui.sculpt_mode_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        return shown.call_args[0][1]

    def test_wrong_selection_gives_one_message_and_no_mode(self):
        self.assertIn("Select one D-NURBS surface", self.refusal("Patch"))

    def test_a_curve_feature_is_refused_with_the_reason(self):
        arc = self.doc.addObject("Part::Feature", "Arc")
        arc.Shape = samples.sample_shape("arc_curve.brep")
        curve = dn.makeSculpt(arc)
        self.assertIn("sculpting works on surfaces", self.refusal(curve.Name))


class TestDragging(SculptModeTestCase):

    def test_press_picks_the_material_point_under_the_cursor(self):
        mode = self.enter()
        pressed = self.screen_of(*MIDDLE)
        gestures.press(self.view, pressed)
        process_events()
        spring = mode.session.active
        self.assertIsNotNone(spring)
        # Drawn where the cursor was (Qt and Coin round positions to whole pixels) ...
        shown = self.screen_of(spring.u, spring.v)
        self.assertLess(np.hypot(shown.x() - pressed.x(), shown.y() - pressed.y()), 2.0)
        # ... near the parameters aimed at (how near, in u and v, depends on the view:
        # a pixel spans up to 0.01 where the surface is seen obliquely).
        self.assertAlmostEqual(spring.u, MIDDLE[0], delta=0.05)
        self.assertAlmostEqual(spring.v, MIDDLE[1], delta=0.05)
        expected = mode.session.model.evaluate(spring.u, spring.v)
        self.assertLess(np.linalg.norm(spring.target - expected), 1e-9)

    def test_press_off_the_surface_is_left_to_the_navigation(self):
        mode = self.enter()
        gestures.press(self.view, QtCore.QPointF(3, 3))
        gestures.release(self.view, QtCore.QPointF(3, 3))
        process_events()
        self.assertIsNone(mode.session.active)
        self.assertEqual(mode.session.springs, [])

    def test_drag_pulls_the_material_point_toward_the_target_and_release_lets_go(self):
        mode = self.enter()
        start = self.screen_of(*MIDDLE)
        gestures.press(self.view, start)
        spring = mode.session.active
        rest = spring.target.copy()  # where the material point was when picked
        end = self.drag(start, [(0, -10 * k) for k in range(1, 9)], press=False)
        self.assertIs(mode.session.active, spring)
        target = spring.target.copy()
        pulled = np.linalg.norm(target - rest)
        self.assertGreater(pulled, 5.0)  # 80 pixels up the screen: several mm
        # The target lies where the cursor is, in the plane facing the camera.
        cursor = gestures.qt_position(self.view, mode.interaction.screen_position(target))
        self.assertLess(abs(cursor.x() - end.x()) + abs(cursor.y() - end.y()), 2.0)
        self.assertTrue(wait_steps(mode, 40))
        point = mode.session.model.evaluate(spring.u, spring.v)
        self.assertLess(np.linalg.norm(target - point), 0.5 * pulled)
        self.assertGreater(np.dot(point - rest, target - rest), 0.5 * pulled ** 2)
        gestures.release(self.view, end)
        process_events()
        self.assertIsNone(mode.session.active)
        self.assertEqual(mode.session.springs, [])
        moved = np.linalg.norm(point - rest)
        self.assertTrue(wait_steps(mode, 40))
        back = np.linalg.norm(mode.session.model.evaluate(spring.u, spring.v) - rest)
        self.assertLess(back, 0.5 * moved)  # without the spring it swings back

    def test_shift_release_pins_and_a_pinned_spring_can_be_moved_again(self):
        mode = self.enter()
        start = self.screen_of(*MIDDLE)
        end = self.drag(start, [(0, -10 * k) for k in range(1, 6)], QtCore.Qt.ShiftModifier)
        gestures.release(self.view, end, QtCore.Qt.ShiftModifier)
        process_events()
        self.assertEqual(len(mode.session.springs), 1)
        pinned = mode.session.springs[0]
        first_target = pinned.target.copy()
        self.assertTrue(wait_steps(mode, 20))
        again = self.screen_of(pinned.u, pinned.v)
        end = self.drag(again, [(10 * k, 0) for k in range(1, 6)])
        self.assertIs(mode.session.active, pinned)
        gestures.release(self.view, end)  # no Shift: a pinned spring stays pinned
        process_events()
        self.assertEqual(mode.session.springs, [pinned])
        self.assertGreater(np.linalg.norm(pinned.target - first_target), 2.0)

    def test_pause_stops_the_motion_and_resume_goes_on(self):
        mode = self.enter()
        self.drag(self.screen_of(*MIDDLE), [(0, -40)])
        mode.pause_button.setChecked(True)
        run_events(0.2)
        frozen = mode.session.p.copy()
        shown = mode.frames_shown
        run_events(0.5)
        self.assertEqual(mode.frames_shown, shown)
        np.testing.assert_array_equal(mode.session.p, frozen)
        mode.pause_button.setChecked(False)
        self.assertTrue(wait_steps(mode, 5))
        self.assertGreater(np.abs(mode.session.p - frozen).max(), 1e-6)

    def test_the_frame_rate_is_shown(self):
        mode = self.enter()
        self.assertTrue(wait_steps(mode, 30))
        run_events(0.6)
        self.assertRegex(mode.fps_label.text(), r"^\d+ frames/s")
        self.assertGreater(mode.fps(), 0.0)


class TestDynamicWeights(SculptModeTestCase):

    weights = "dynamic"

    def test_drag_with_dynamic_weights_moves_points_and_weights(self):
        mode = self.enter()
        self.assertEqual(mode.session.simulation.weights, "dynamic")
        end = self.drag(self.screen_of(*MIDDLE), [(0, -10 * k) for k in range(1, 7)])
        spring = mode.session.active
        rest = mode.session.model.evaluate(spring.u, spring.v)
        pulled = np.linalg.norm(spring.target - rest)
        # how many steps ran during the drag depends on the machine's timing (the solver
        # steps on its own thread while the mouse moves; on a loaded machine 60 steps
        # after it were not always enough), so let the slower dynamic-weight motion run
        # until the point is there, for at most 400 more steps
        last = mode.frames_shown + 400

        def there_or_done():
            point = mode.session.model.evaluate(spring.u, spring.v)
            return (np.linalg.norm(spring.target - point) < 0.6 * pulled
                    or mode.frames_shown >= last)

        wait_until(there_or_done, 120.0)
        point = mode.session.model.evaluate(spring.u, spring.v)
        self.assertLess(np.linalg.norm(spring.target - point), 0.6 * pulled)
        weights = mode.session.p[3::4]
        self.assertGreater(np.abs(weights - 1.0).max(), 1e-6)
        gestures.release(self.view, end)


class TestPanel(SculptModeTestCase):

    def test_material_sliders_reach_the_solver(self):
        mode = self.enter()
        mode.sliders["mass"].setValue(5.0)
        mode.sliders["damping"].setValue(0.0)
        mode.sliders["tension"].setValue(3.0)
        mode.sliders["rigidity"].setValue(0.5)
        core = mode.session.applied()._sim.material(0)
        self.assertEqual(core.mass, 5.0)
        self.assertEqual(core.damping, 0.0)
        self.assertEqual(list(core.tension)[:2], [3.0, 3.0])  # the sample's alphas are equal
        self.assertEqual(list(core.rigidity)[:3], [0.5, 0.5, 0.5])

    def test_slider_scales_unequal_components_keeping_their_ratios(self):
        self.obj.TensionU, self.obj.TensionV = 2.0, 0.5
        self.doc.recompute()
        mode = self.enter()
        self.assertEqual(mode.sliders["tension"].value(), 2.0)
        mode.sliders["tension"].setValue(8.0)
        core = mode.session.applied()._sim.material(0)
        self.assertEqual(list(core.tension)[:2], [8.0, 2.0])

    def test_stiffness_slider_reaches_the_held_spring(self):
        mode = self.enter()
        self.drag(self.screen_of(*MIDDLE), [(0, -20)])
        mode.sliders["stiffness"].setValue(2500.0)
        simulation = mode.session.applied()
        handle = mode.session.active.handle[1]
        self.assertEqual(simulation.spring(handle)[3], 2500.0)

    def test_time_step_and_weights_reach_the_solver(self):
        mode = self.enter()
        mode.sliders["dt"].setValue(0.02)
        mode.weights_box.setCurrentText("Dynamic")
        simulation = mode.session.applied()
        self.assertEqual(simulation.dt, 0.02)
        self.assertEqual(simulation.weights, "dynamic")

    def test_tension_and_rigidity_both_zero_is_refused_in_the_panel(self):
        mode = self.enter()
        mode.sliders["tension"].setValue(0.0)
        mode.sliders["rigidity"].setValue(0.0)
        self.assertIn("tension or rigidity must be > 0", mode.status.text())
        self.assertGreater(max(mode.session.material["rigidity"]), 0.0)


class TestLeaving(SculptModeTestCase):

    def pin_a_spring(self, mode):
        start = self.screen_of(*MIDDLE)
        end = self.drag(start, [(0, -10 * k) for k in range(1, 6)], QtCore.Qt.ShiftModifier)
        gestures.release(self.view, end, QtCore.Qt.ShiftModifier)
        process_events()
        self.assertEqual(len(mode.session.springs), 1)
        return mode.session.springs[0]

    def assert_left(self, mode):
        self.assertTrue(mode.finished)
        self.assertFalse(mode.timer.isActive())
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertTrue(self.obj.ViewObject.Visibility)
        self.assertEqual(self.view.getSceneGraph().findChild(mode.scene.root), -1)

    def test_ok_keeps_the_pinned_spring_in_one_undo_step_and_undo_restores(self):
        mode = self.enter()
        spring = self.pin_a_spring(mode)
        mode.sliders["tension"].setValue(2.0)
        self.assertTrue(wait_steps(mode, 10))
        mode.set_paused(True)
        # The equilibrium the session settles to, solved directly from its live state.
        live = mode.session.applied()
        self.assertTrue(live.relax(tol=1e-11)["converged"])
        settled = live.model
        undo_before = self.doc.UndoCount
        self.assertTrue(mode.accept())
        process_events()
        self.assert_left(mode)
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.assertTrue(self.obj.isValid(), self.obj.getStatusString())
        self.assertEqual(list(self.obj.SpringU), [spring.u])
        self.assertEqual(list(self.obj.SpringV), [spring.v])
        self.assertEqual(self.obj.SpringStiffness[0], spring.stiffness)
        self.assertEqual((self.obj.TensionU, self.obj.TensionV), (2.0, 2.0))
        # A recompute reproduces the shape the session settles to.
        kept = solver.Surface.from_part(self.obj.Shape.Faces[0].Surface)
        for u, v in ((0.3, 0.4), MIDDLE, (2.2, 2.9), (spring.u, spring.v)):
            np.testing.assert_allclose(kept.evaluate(u, v), settled.evaluate(u, v), atol=1e-6)
        self.doc.undo()
        self.doc.recompute()
        self.assertEqual(len(self.obj.SpringU), 0)
        self.assertEqual(self.obj.TensionU, 1.0)
        np.testing.assert_allclose(poles_of(self.obj), self.poles_before, atol=1e-9)

    def click_task_button(self, which):
        """Click the task panel's own OK or Cancel button, as a user does."""
        from PySide2 import QtWidgets

        for box in FreeCADGui.getMainWindow().findChildren(QtWidgets.QDialogButtonBox):
            button = box.button(which)
            if button is not None and button.isVisible():
                button.click()
                process_events()
                return
        self.fail(f"no visible task panel button {which}")

    def test_the_panels_ok_and_cancel_buttons(self):
        from PySide2 import QtWidgets

        mode = self.enter()
        spring = self.pin_a_spring(mode)
        self.click_task_button(QtWidgets.QDialogButtonBox.Ok)
        self.assertTrue(wait_until(lambda: mode.finished, 5.0))
        self.assert_left(mode)
        self.assertEqual(list(self.obj.SpringU), [spring.u])
        kept_target = self.obj.SpringTarget[0]
        second = self.enter()
        moved = self.pin_a_spring(second)  # presses on the kept spring: moves it
        self.assertGreater((FreeCAD.Vector(*moved.target) - kept_target).Length, 1.0)
        self.click_task_button(QtWidgets.QDialogButtonBox.Cancel)
        self.assertTrue(wait_until(lambda: second.finished, 5.0))
        self.assert_left(second)
        self.assertEqual(list(self.obj.SpringU), [spring.u])
        self.assertEqual(self.obj.SpringTarget[0], kept_target)

    def test_cancel_leaves_the_document_as_it_was(self):
        undo_before = self.doc.UndoCount
        mode = self.enter()
        self.pin_a_spring(mode)
        mode.sliders["mass"].setValue(3.0)
        self.assertTrue(wait_steps(mode, 10))
        self.assertTrue(mode.reject())
        process_events()
        self.assert_left(mode)
        self.assertEqual(self.doc.UndoCount, undo_before)
        self.assertEqual(len(self.obj.SpringU), 0)
        self.assertEqual(self.obj.Mass, 1.0)
        np.testing.assert_array_equal(poles_of(self.obj), self.poles_before)

    def test_escape_in_the_3d_view_cancels(self):
        mode = self.enter()
        self.pin_a_spring(mode)
        gestures.key(self.view, QtCore.Qt.Key_Escape)
        self.assertTrue(wait_until(lambda: mode.finished, 5.0))
        process_events()
        self.assert_left(mode)
        self.assertEqual(len(self.obj.SpringU), 0)

    def test_closing_the_dialog_from_outside_stops_the_timer(self):
        mode = self.enter()
        self.assertTrue(wait_steps(mode, 3))
        FreeCADGui.Control.closeDialog()
        process_events()
        self.assertTrue(wait_until(lambda: mode.finished, 5.0))
        self.assert_left(mode)
        frames = mode.frames_shown
        run_events(0.3)
        self.assertEqual(mode.frames_shown, frames)

    def test_closing_the_document_while_sculpting_ends_the_mode(self):
        mode = self.enter()
        self.drag(self.screen_of(*MIDDLE), [(0, -30)])
        self.assertTrue(wait_steps(mode, 3))
        FreeCAD.closeDocument(self.doc.Name)
        process_events()
        self.assertTrue(wait_until(lambda: mode.finished, 5.0))
        self.assertFalse(mode.timer.isActive())
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.mode = None

    def test_deleting_the_feature_while_sculpting_ends_the_mode(self):
        mode = self.enter()
        self.assertTrue(wait_steps(mode, 3))
        self.doc.removeObject(self.obj.Name)
        self.assertTrue(wait_until(lambda: mode.finished and not
                                   FreeCADGui.Control.activeDialog(), 5.0))
        self.assertFalse(mode.timer.isActive())
        self.assertEqual(self.view.getSceneGraph().findChild(mode.scene.root), -1)

    def test_ok_without_changes_adds_no_undo_step(self):
        undo_before = self.doc.UndoCount
        mode = self.enter()
        self.assertTrue(wait_steps(mode, 3))
        self.assertTrue(mode.accept())
        process_events()
        self.assert_left(mode)
        self.assertEqual(self.doc.UndoCount, undo_before)

    def test_ok_that_the_feature_cannot_recompute_keeps_the_session(self):
        mode = self.enter()
        self.pin_a_spring(mode)
        self.obj.MaxSteps = 1
        mode.weights_box.setCurrentText("Dynamic")  # no equilibrium in one step
        with mock.patch("DNurbsWorkbench.gui.sculpt_mode.show_error") as shown:
            self.assertFalse(mode.accept())
        shown.assert_called_once()
        self.assertIn("no equilibrium", shown.call_args[0][1])
        self.assertFalse(mode.finished)
        self.assertTrue(mode.timer.isActive())
        self.assertEqual(self.obj.Weights, "Frozen")
        self.assertEqual(len(self.obj.SpringU), 0)
        self.assertTrue(self.obj.isValid(), self.obj.getStatusString())


if __name__ == "__main__":
    unittest.main()
