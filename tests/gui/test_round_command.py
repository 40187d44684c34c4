# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/round_command.py and gui/round_panel.py in the FreeCAD window: round a box edge
through the command, pick another edge in the panel, preview, OK / Cancel, undo."""

import unittest
from unittest import mock

import FreeCAD
import FreeCADGui

from tests.support.gui import CommandTestMixin, isometric_view_ink, process_events

COMMAND = "DNurbs_Round"


def edge_at(shape, x, y, z):
    for i, e in enumerate(shape.Edges):
        if (e.CenterOfMass - FreeCAD.Vector(x, y, z)).Length < 1e-9:
            return "Edge%d" % (i + 1)
    raise LookupError("no edge there")


class RoundCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.box = self.doc.addObject("Part::Box", "Box")
        self.box.Length = self.box.Width = self.box.Height = 20
        self.doc.recompute()
        self.front = edge_at(self.box.Shape, 10, 0, 20)
        self.back = edge_at(self.box.Shape, 10, 20, 20)

    def run_command(self):
        self.select_and_run(COMMAND, ("Box", self.front))
        return self.doc.getObject("Round")

    def rounds(self):
        return self.objects_named("Round")


class TestRoundCommand(RoundCommandTestCase):

    def test_creates_the_feature_and_opens_its_panel(self):
        obj = self.run_command()
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.Status)
        self.assertEqual(list(obj.Edges), [self.front])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertTrue(self.box.ViewObject.Visibility)     # shown to pick edges

    def test_pick_preview_ok_is_one_undo_step(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(self.doc.Name, "Box", self.back)   # a click in 3D
        process_events()
        self.assertEqual(panel.edge_names(), [self.front, self.back])
        panel.radius.setValue(3.0)
        self.assertTrue(panel.apply())
        self.assertIn("2 edge(s)", obj.Status)
        self.assertTrue(panel.accept())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.box.ViewObject.Visibility)
        self.assertEqual(float(obj.Radius), 3.0)
        self.assertLess(obj.Shape.Volume, 8000.0 - 2 * 35.0)
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.rounds(), [])

    def test_cancel_removes_the_new_feature(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.rounds(), [])
        self.assertTrue(self.box.ViewObject.Visibility)

    def test_too_large_radius_keeps_the_panel_open_with_the_reason(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.radius.setValue(30.0)
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("radius 30 mm exceeds", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()

    def test_the_3d_view_shows_the_rounded_box(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.accept()
        self.assertGreater(isometric_view_ink("round"), 0.05)

    def test_selection_that_does_not_fit(self):
        FreeCADGui.Selection.addSelection(self.doc.Name, "Box", "Face1")
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertIn("Select one or more edges", shown.call_args[0][1])
        self.assertEqual(self.rounds(), [])


if __name__ == "__main__":
    unittest.main()
