# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/fit_command.py and gui/fit_panel.py in the FreeCAD window: fit a surface to a
selected point cloud through the command, edit it in the task panel, undo."""

import unittest
from unittest import mock

import FreeCAD
import FreeCADGui
import Points

from DNurbsWorkbench.geometry import _fit_samples as samples

from tests.support.gui import CommandTestMixin, process_events

COMMAND = "DNurbs_Fit"


class FitCommandTest(CommandTestMixin, unittest.TestCase):
    def setUp(self):
        super().setUp()
        self.cloud = self.doc.addObject("Points::Feature", "Cloud")
        kernel = Points.Points()
        kernel.addPoints([FreeCAD.Vector(*map(float, p)) for p in samples.convex_concave_19()])
        self.cloud.Points = kernel
        self.doc.recompute()

    def run_command(self):
        self.select_and_run(COMMAND, "Cloud")
        return self.doc.getObject("Fit")

    def fits(self):
        return self.objects_named("Fit")

    def test_command_creates_the_fit_and_the_panel_edits_it_in_one_undo_step(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command()
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel = obj.ViewObject.Proxy.panel
        panel.integers["PolesU"].setValue(6)
        panel.gcv.setChecked(True)
        self.assertFalse(panel.c.isEnabled())
        self.assertTrue(panel.accept())
        process_events()
        self.assertEqual(obj.PolesU, 6)
        self.assertTrue(obj.ChooseByGCV)
        self.assertGreater(obj.ChosenC, 0)
        self.assertIn("GCV", obj.Status)
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.fits(), [])

    def test_cancel_removes_the_new_fit(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.fits(), [])

    def test_selection_without_points_is_refused(self):
        self.doc.addObject("App::DocumentObjectGroup", "Group")
        FreeCADGui.Selection.addSelection(self.doc.Name, "Group")
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertIn("Select one object holding points", shown.call_args[0][1])
        self.assertEqual(self.fits(), [])

    def test_bad_value_in_the_panel_keeps_it_open(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.apply()
        self.assertIn("rms", panel.result.text())
        panel.c.setText("stiff")
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        shown.assert_called_once()
        self.assertIn("not a number", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.c.setText("1e5")
        panel.integers["DegreeU"].setValue(5)
        panel.integers["PolesU"].setValue(5)  # too few poles for degree 5: the feature says so
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("too few for degree 5", shown.call_args[0][1])
        panel.reject()


if __name__ == "__main__":
    unittest.main()
