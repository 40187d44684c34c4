# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/ffd_command.py and gui/ffd_panel.py in the FreeCAD window: make a free-form
deformation through its command, edit it in the task panel (springs added by
clicking the shape), undo, cancel, render the 3D view."""

import unittest
from unittest import mock

import FreeCAD
import FreeCADGui

from tests.support.gui import CommandTestMixin, isometric_view_ink, process_events

COMMAND = "DNurbs_FFD"


class FFDCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.box = self.doc.addObject("Part::Box", "Box")
        self.box.Length, self.box.Width, self.box.Height = 10, 8, 6
        self.doc.recompute()

    def run_command(self):
        self.select_and_run(COMMAND, "Box")
        return self.doc.getObject("FFD")

    def ffds(self):
        return self.objects_named("FFD")


class TestCreate(FFDCommandTestCase):

    def test_command_creates_the_feature_and_opens_its_panel(self):
        obj = self.run_command()
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIs(obj.Base, self.box)
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertTrue(self.box.ViewObject.Visibility)  # shown while editing, for picking

    def test_ok_keeps_one_undo_step_with_the_panel_edits(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.held["zmin"].setChecked(True)
        panel.values["RigidityUU"][0].setValue(0.5)
        self.assertTrue(panel.accept())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertEqual(len(obj.SpringPoint), 1)
        self.assertEqual(tuple(obj.SpringPoint[0]), (5.0, 4.0, 6.0))
        self.assertEqual(list(obj.HeldFaces), ["zmin"])
        self.assertEqual(obj.RigidityUU, 0.5)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertGreater(obj.Shape.BoundBox.ZMax, 6.5)
        self.assertFalse(self.box.ViewObject.Visibility)
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.ffds(), [])

    def test_clicking_the_shape_adds_a_spring_there(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.picker.addSelection(self.doc.Name, "Box", "Face6", (2.0, 3.0, 6.0))
        panel.picker.addSelection(self.doc.Name, "FFD", "Face6", (2.0, 3.0, 6.0))  # not the base
        rows = panel.spring_values()
        self.assertEqual(rows, [[2.0, 3.0, 6.0, 2.0, 3.0, 6.0 + 0.2 * 6.0, 100.0]])
        panel.reject()

    def test_cancel_removes_the_new_feature(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.ffds(), [])
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertTrue(self.box.ViewObject.Visibility)

    def test_the_3d_view_shows_the_deformed_shape(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.held["zmin"].setChecked(True)
        panel.accept()
        self.assertGreater(isometric_view_ink("ffd"), 0.05)


class TestRefusals(FFDCommandTestCase):

    def test_nothing_selected(self):
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertIn("Select one object with a shape", shown.call_args[0][1])
        self.assertEqual(self.ffds(), [])

    def test_bad_value_in_the_panel_keeps_it_open_with_the_reason(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.values["LatticeX"][0].setValue(0)
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("LatticeX must be at least", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()

    def test_bad_cell_in_the_spring_table_is_named(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.springs.item(0, 6).setText("stiff")
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.apply())
        self.assertIn("spring 1: stiffness 'stiff' is not a number", shown.call_args[0][1])
        panel.reject()


class TestEditExisting(FFDCommandTestCase):

    def test_double_click_edits_in_its_own_transaction_and_cancel_restores(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.accept()
        process_events()
        obj.ViewObject.Proxy.doubleClicked(obj.ViewObject)
        process_events()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        panel.apply()
        self.assertEqual(len(obj.SpringPoint), 1)
        panel.reject()
        process_events()
        self.assertEqual(len(obj.SpringPoint), 0)
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.box.ViewObject.Visibility)  # the feature still uses it
        self.assertIsNotNone(FreeCAD.ActiveDocument.getObject("FFD"))


if __name__ == "__main__":
    unittest.main()
