# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/trim_command.py, gui/trim_panel.py and gui/trim_view_provider.py in the FreeCAD
window: trim a face with a sketch through the command, edit it in the task panel,
undo, cancel, render the 3D view."""

import os
import unittest
from unittest import mock

import FreeCAD
import FreeCADGui
import Part

from DNurbsWorkbench.geometry.trim_fig1 import flat_patch

from tests.support.gui import CommandTestMixin, ink_fraction, process_events
from tests.support.paths import scratch_dir

COMMAND = "DNurbs_TrimmedPatch"


class TrimCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.patch = self.doc.addObject("Part::Feature", "Patch")
        self.patch.Shape = Part.Face(flat_patch(7, 100.0, 4.0))
        self.sketch = self.doc.addObject("Sketcher::SketchObject", "Loops")
        for radius in (1.7, 0.6):  # an annulus in (u, v) in [0, 4]^2
            self.sketch.addGeometry(Part.Circle(FreeCAD.Vector(2, 2, 0), FreeCAD.Vector(0, 0, 1), radius))
        self.doc.recompute()

    def run_command(self, with_sketch=True):
        self.select_and_run(COMMAND, ("Patch", "Face1"), *(["Loops"] if with_sketch else []))
        return self.doc.getObject("TrimmedPatch")

    def patches(self):
        return self.objects_named("TrimmedPatch")


class TestCreate(TrimCommandTestCase):

    def test_command_trims_the_face_with_the_selected_sketch(self):
        obj = self.run_command()
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(list(obj.Loops), [self.sketch])
        self.assertEqual(len(obj.Shape.Faces[0].Wires), 2)
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.patch.ViewObject.Visibility)
        self.assertFalse(self.sketch.ViewObject.Visibility)
        self.assertEqual(obj.ViewObject.Proxy.claimChildren(), [self.patch, self.sketch])

    def test_ok_keeps_one_undo_step_with_the_panel_edits(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.add_default_spring()
        u, v = float(panel.springs.item(0, 0).text()), float(panel.springs.item(0, 1).text())
        self.assertTrue(obj.Shape.Faces[0].isPartOfDomain(u, v))  # on the material
        panel.depth.setValue(2)
        panel.boundary["LeafRule"].setCurrentText("Points")
        self.assertTrue(panel.accept())
        process_events()
        self.assertEqual((len(obj.SpringU), obj.QuadratureDepth, obj.LeafRule), (1, 2, "Points"))
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.patches(), [])

    def test_cancel_removes_the_new_feature(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.patches(), [])
        self.assertTrue(self.patch.ViewObject.Visibility)

    def test_the_3d_view_shows_the_trimmed_patch(self):
        obj = self.run_command()
        obj.ViewObject.Proxy.panel.accept()
        view = FreeCADGui.ActiveDocument.ActiveView
        view.viewTop()
        view.fitAll()
        path = os.path.join(scratch_dir("view-"), "trimmed.png")
        view.saveImage(path, 300, 300, "White")
        ink = ink_fraction(path)
        self.assertGreater(ink, 0.2)
        self.assertLess(ink, 0.95)  # the hole shows


class TestRefusals(TrimCommandTestCase):

    def test_selection_that_does_not_fit(self):
        FreeCADGui.Selection.addSelection(self.doc.Name, "Loops")  # no face
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            FreeCADGui.runCommand(COMMAND)
        shown.assert_called_once()
        self.assertIn("Select one face", shown.call_args[0][1])
        self.assertEqual(self.patches(), [])

    def test_bad_value_in_the_panel_keeps_it_open_with_the_reason(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        panel.fixed.setText("1, 2, x")
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("not a list of integers", shown.call_args[0][1])
        panel.fixed.setText("1000")
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        self.assertIn("FixedControlPoints [1000] out of range", shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()


if __name__ == "__main__":
    unittest.main()
