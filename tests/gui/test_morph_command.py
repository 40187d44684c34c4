# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/morph_command.py, morph_panel.py and morph_animate.py in the FreeCAD window: create a
morph from two selected ellipses, edit it, undo, and play it by stepping T."""

import time
import unittest
from unittest import mock

import FreeCAD
import FreeCADGui

from tests.support.gui import CommandTestMixin, close_panel, process_events

V = FreeCAD.Vector


class MorphCommandTestCase(CommandTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.a = self.doc.addObject("Part::Ellipse", "EllipseA")
        self.b = self.doc.addObject("Part::Ellipse", "EllipseB")
        for e in (self.a, self.b):
            e.MajorRadius, e.MinorRadius = 3.0, 1.0
        self.b.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(0, 0, 1), 90))
        self.doc.recompute()

    def run_command(self, *names):
        self.select_and_run("DNurbs_Morph", *names)
        return self.doc.getObject("Morph")

    def morphs(self):
        return self.objects_named("Morph")


class TestMorphCommand(MorphCommandTestCase):

    def test_command_creates_the_feature_and_opens_its_panel(self):
        obj = self.run_command("EllipseA", "EllipseB")
        self.assertIsNotNone(obj)
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertIs(obj.ShapeA[0], self.a)
        self.assertIs(obj.ShapeB[0], self.b)
        self.assertEqual(len(obj.Shape.Faces), 1)
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.assertFalse(self.a.ViewObject.Visibility)
        self.assertEqual(obj.ViewObject.Proxy.claimChildren(), [self.a, self.b])

    def test_panel_edits_are_one_undo_step(self):
        undo_before = self.doc.UndoCount
        obj = self.run_command("EllipseA", "EllipseB")
        panel = obj.ViewObject.Proxy.panel
        panel.fields["PreserveRotation"][0].setChecked(True)
        panel.fields["T"][0].setValue(0.3)
        self.assertTrue(panel.accept())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertTrue(obj.PreserveRotation)
        self.assertEqual(obj.Output, "Section")       # setting T shows the section
        self.assertEqual(len(obj.Shape.Edges), 1)
        self.assertIn("helical blend", obj.Status)
        self.assertEqual(self.doc.UndoCount, undo_before + 1)
        self.doc.undo()
        self.assertEqual(self.morphs(), [])

    def test_cancel_removes_the_new_feature(self):
        obj = self.run_command("EllipseA", "EllipseB")
        obj.ViewObject.Proxy.panel.reject()
        process_events()
        self.assertEqual(self.morphs(), [])
        self.assertTrue(self.a.ViewObject.Visibility)

    def test_one_selected_object_is_not_enough(self):
        with mock.patch("DNurbsWorkbench.gui.feature_command.show_error") as shown:
            self.assertIsNone(self.run_command("EllipseA"))
        self.assertIn("two or more closed planar profiles", shown.call_args[0][1])


class TestMorphAnimation(MorphCommandTestCase):

    def setUp(self):
        super().setUp()
        import DNurbsWorkbench as dn

        self.obj = dn.makeMorph(self.a, self.b)
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(self.doc.Name, self.obj.Name)
        FreeCADGui.runCommand("DNurbs_MorphAnimate")
        process_events()
        self.assertTrue(FreeCADGui.Control.activeDialog())
        self.panel = self.obj.ViewObject.Proxy.animation

    def test_opens_on_the_section_and_steps_t(self):
        self.assertEqual(self.obj.Output, "Section")
        self.assertEqual(self.obj.T, 0.5)
        self.panel.step()
        self.assertAlmostEqual(self.obj.T, 0.52, places=12)
        self.assertEqual(len(self.obj.Shape.Edges), 1)
        self.panel.slider.setValue(200)
        self.assertEqual(self.obj.T, 1.0)
        self.panel.step()                               # wraps around
        self.assertEqual(self.obj.T, 0.0)
        self.assertIn("T = 0.000", self.panel.label.text())

    def test_play_advances_t_until_paused(self):
        self.panel.toggle()
        self.assertTrue(self.panel.playing)
        start = time.time()
        while time.time() - start < 0.6:
            process_events()
        self.panel.toggle()
        self.assertFalse(self.panel.playing)
        self.assertNotEqual(self.obj.T, 0.5)
        self.assertEqual(self.panel.play_button.text(), "Play")

    def test_cancel_restores_the_surface(self):
        self.panel.step()
        self.panel.reject()
        process_events()
        self.assertEqual((self.obj.T, self.obj.Output), (0.5, "Surface"))
        self.assertEqual(len(self.obj.Shape.Faces), 1)
        self.assertFalse(FreeCADGui.Control.activeDialog())

    def test_needs_a_selected_morph(self):
        close_panel()
        FreeCADGui.Selection.clearSelection()
        with mock.patch("DNurbsWorkbench.gui.morph_animate.show_error") as shown:
            FreeCADGui.runCommand("DNurbs_MorphAnimate")
        self.assertIn("Select one morph feature", shown.call_args[0][1])


if __name__ == "__main__":
    unittest.main()
