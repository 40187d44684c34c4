# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/sculpt_command.py and gui/sculpt_panel.py in the FreeCAD window: create a D-NURBS
surface through its command, edit it in the task panel, undo, render the 3D view."""

import unittest
from unittest import mock

import FreeCADGui

from DNurbsWorkbench import samples

from tests.support.gui import CommandTestMixin, isometric_view_ink, process_events

COMMAND = "DNurbs_SculptFeature"


class SculptCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.patch = self.doc.addObject("Part::Feature", "Patch")
        self.patch.Shape = samples.sample_shape("wavy_patch.brep")
        self.doc.recompute()

    def run_command_on(self, sub_element="Face1"):
        self.select_and_run(COMMAND, ("Patch", sub_element))
        return self.doc.getObject("Sculpt")

    def sculpts(self):
        return self.objects_named("Sculpt")


class TestCreate(SculptCommandTestCase):

    def test_command_creates_the_feature_and_opens_its_panel(self):
        obj = self.run_command_on()
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIs(obj.Source[0], self.patch)
        self.assertEqual(list(obj.Source[1]), ["Face1"])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.patch.ViewObject.Visibility)

    def test_ok_keeps_one_undo_step_with_the_panel_edits(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command_on()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.material["TensionU"][0].setValue(3.0)
        self.assertTrue(panel.accept())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertEqual(len(obj.SpringU), 1)
        self.assertEqual(obj.TensionU, 3.0)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.sculpts(), [])

    def test_cancel_removes_the_new_feature(self):
        obj = self.run_command_on()
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.sculpts(), [])
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertTrue(self.patch.ViewObject.Visibility)  # hidden by the command, shown again

    def test_the_3d_view_shows_the_surface(self):
        obj = self.run_command_on()
        obj.ViewObject.Proxy.panel.accept()
        self.assertGreater(isometric_view_ink("sculpt"), 0.05)


class TestRefusals(SculptCommandTestCase):

    def test_selection_that_does_not_fit(self):
        box = self.doc.addObject("Part::Box", "Box")
        self.doc.recompute()
        FreeCADGui.Selection.addSelection(self.doc.Name, "Box")  # six faces: which one?
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertIn("Select one B-spline face", shown.call_args[0][1])
        self.assertEqual(self.sculpts(), [])
        self.assertIsNotNone(box)

    def test_solver_not_built_gives_one_message_and_no_feature(self):
        from DNurbsWorkbench import solver

        FreeCADGui.Selection.addSelection(self.doc.Name, "Patch", "Face1")
        with mock.patch.object(solver, "available", return_value=False), \
                mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once_with("D-NURBS surface", "DNurbs solver not built: run make")
        self.assertEqual(self.sculpts(), [])

    def test_bad_value_in_the_panel_keeps_it_open_with_the_reason(self):
        obj = self.run_command_on()
        panel = obj.ViewObject.Proxy.panel
        panel.material["Mass"][0].setValue(-2.0)
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("Mass must be > 0", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()


class TestEditExisting(SculptCommandTestCase):

    def test_double_click_edits_in_its_own_transaction(self):
        obj = self.run_command_on()
        obj.ViewObject.Proxy.panel.accept()
        process_events()
        undo_before = self.doc.UndoCount
        obj.ViewObject.Proxy.doubleClicked(obj.ViewObject)
        process_events()
        panel = obj.ViewObject.Proxy.panel
        panel.boundary["BoundaryVMax"].setCurrentText("Free")
        panel.accept()
        self.assertEqual(obj.BoundaryVMax, "Free")
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(obj.BoundaryVMax, "Fixed")

    def test_cancel_restores_the_edited_properties(self):
        obj = self.run_command_on()
        obj.ViewObject.Proxy.panel.accept()
        process_events()
        obj.ViewObject.Proxy.doubleClicked(obj.ViewObject)
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.apply()
        self.assertEqual(len(obj.SpringU), 1)
        panel.reject()
        process_events()
        self.assertEqual(len(obj.SpringU), 0)
        self.assertFalse(FreeCADGui.Control.activeDialog())


if __name__ == "__main__":
    unittest.main()
