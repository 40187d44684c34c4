# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/sweep_* and gui/swing_*: create sweeps and swings through their commands, edit them in
their task panels, undo, render the 3D view (in the FreeCAD window)."""

import os
import unittest
from unittest import mock

import FreeCAD
import FreeCADGui
import Part

from DNurbsWorkbench.gui import commands

from tests.support.gui import CommandTestMixin, isometric_view_ink, process_events

V = FreeCAD.Vector


class CrossSectionCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.profile = self.doc.addObject("Part::Feature", "Profile")
        self.profile.Shape = Part.makeCircle(1.0, V(3, 0, 0), V(0, 1, 0))
        self.trajectory = self.doc.addObject("Part::Feature", "Trajectory")
        self.trajectory.Shape = Part.makeCircle(1.0)
        self.doc.recompute()

    def run_command(self, command, *selection):
        self.select_and_run(command, *selection)

    def features(self, prefix):
        return self.objects_named(prefix)


class TestSwingCommand(CrossSectionCommandTestCase):

    def test_registered_with_icon_and_tooltip(self):
        for command in ("DNurbs_Sweep", "DNurbs_Swing"):
            self.assertIn(command, commands.command_ids())
            self.assertIn(command, FreeCADGui.listCommands())
            resources = commands.command_class(command)().GetResources()
            self.assertTrue(os.path.isfile(resources["Pixmap"]))
            self.assertTrue(resources["ToolTip"])

    def test_command_creates_the_swing_and_ok_commits_one_undo_step(self):
        undo_before = self.doc.UndoCount
        self.run_command("DNurbs_Swing", ("Profile", ""), ("Trajectory", "Edge1"))
        obj = self.doc.getObject("Swing")
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIs(obj.Profile[0][0], self.profile)
        self.assertEqual(list(obj.Trajectory[0][1]), ["Edge1"])
        self.assertFalse(self.profile.ViewObject.Visibility)
        panel = obj.ViewObject.Proxy.panel
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.add_default_spring()
        panel.constraints["TrajectoryHeldU"].setText("0, 0.5")
        panel.alpha.setValue(1.5)
        self.assertTrue(panel.accept())
        process_events()
        self.assertEqual(obj.TrajectoryHeldU, [0.0, 0.5])
        self.assertEqual(len(obj.SpringU), 1)
        self.assertEqual(obj.Alpha, 1.5)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.features("Swing"), [])

    def test_cancel_removes_the_new_feature(self):
        self.run_command("DNurbs_Swing", ("Profile", ""), ("Trajectory", ""))
        self.doc.getObject("Swing").ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.features("Swing"), [])
        self.assertTrue(self.profile.ViewObject.Visibility)

    def test_generator_spring_rows_go_to_the_generator(self):
        self.run_command("DNurbs_Swing", ("Profile", ""), ("Trajectory", ""))
        obj = self.doc.getObject("Swing")
        panel = obj.ViewObject.Proxy.panel
        panel.add_spring_row("profile", 0.5, 0.0, (4.5, 0.0, 0.0), 5.0)
        panel.constraints["ProfileFixed"].setText("0, 1")
        self.assertTrue(panel.accept())
        self.assertEqual(obj.ProfileSpringU, [0.5])
        self.assertEqual(obj.ProfileSpringTarget, [V(4.5, 0, 0)])
        self.assertEqual(obj.ProfileFixed, [0, 1])
        self.assertEqual(obj.SpringU, [])

    def test_bad_cell_keeps_the_panel_open(self):
        self.run_command("DNurbs_Swing", ("Profile", ""), ("Trajectory", ""))
        panel = self.doc.getObject("Swing").ViewObject.Proxy.panel
        panel.constraints["ProfileFixed"].setText("zero")
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("ProfileFixed", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()

    def test_selection_that_does_not_fit(self):
        FreeCADGui.Selection.addSelection(self.doc.Name, "Profile")
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand("DNurbs_Swing")
        shown.assert_called_once()
        self.assertIn("Select the profile", shown.call_args[0][1])
        self.assertEqual(self.features("Swing"), [])


class TestSweepCommand(CrossSectionCommandTestCase):

    def setUp(self):
        super().setUp()
        self.profile.Shape = Part.makeCircle(2.0)
        self.trajectory.Shape = Part.makeLine(V(0, 0, 0), V(0, 0, 10))
        self.doc.recompute()

    def test_command_creates_the_sweep_and_the_view_shows_it(self):
        self.run_command("DNurbs_Sweep", ("Profile", ""), ("Trajectory", ""))
        obj = self.doc.getObject("Sweep")
        self.assertTrue(obj.isValid(), obj.getStatusString())
        panel = obj.ViewObject.Proxy.panel
        panel.frame.setCurrentText("Translate")
        self.assertTrue(panel.accept())
        self.assertEqual(obj.Frame, "Translate")
        self.assertEqual(obj.ViewObject.Proxy.claimChildren(), [self.profile, self.trajectory])
        self.assertGreater(isometric_view_ink("sweep"), 0.05)

    def test_double_click_edits_in_its_own_transaction(self):
        self.run_command("DNurbs_Sweep", ("Profile", ""), ("Trajectory", ""))
        obj = self.doc.getObject("Sweep")
        obj.ViewObject.Proxy.panel.accept()
        process_events()
        undo_before = self.doc.UndoCount
        obj.ViewObject.Proxy.doubleClicked(obj.ViewObject)
        process_events()
        panel = obj.ViewObject.Proxy.panel
        panel.solid.setChecked(False)
        panel.accept()
        self.assertEqual(obj.Shape.ShapeType, "Face")
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertTrue(obj.Solid)


if __name__ == "__main__":
    unittest.main()
