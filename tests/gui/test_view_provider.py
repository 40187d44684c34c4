# SPDX-License-Identifier: GPL-3.0-or-later
"""gui/view_provider.py: the base view provider saves, reopens and opens its task panel."""

import os
import unittest

import FreeCAD
import FreeCADGui
import Part

from DNurbsWorkbench import paths
from DNurbsWorkbench.features._state import StateMixin
from DNurbsWorkbench.gui.view_provider import ViewProviderDNurbs

from tests.support.documents import DocumentTestMixin, saved_python_states
from tests.support.gui import activate_workbench, process_events


class UnitBox(StateMixin):
    def __init__(self, obj):
        obj.Proxy = self

    def execute(self, obj):
        obj.Shape = Part.makeBox(1, 1, 1)


class EmptyPanel:
    """The smallest task panel FreeCAD accepts: one empty widget."""

    def __init__(self):
        from PySide2 import QtWidgets

        self.form = QtWidgets.QWidget()

    def accept(self):
        FreeCADGui.ActiveDocument.resetEdit()
        return True

    def reject(self):
        FreeCADGui.ActiveDocument.resetEdit()
        return True


class ViewProviderUnitBox(ViewProviderDNurbs):
    icon_file = "DNurbs_FFD.svg"

    def task_panel(self, obj):
        return EmptyPanel()


class TestViewProvider(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        activate_workbench()  # task panels need the Combo View, which NoneWorkbench lacks
        super().setUp()
        obj = self.doc.addObject("Part::FeaturePython", "Box")
        UnitBox(obj)
        ViewProviderUnitBox(obj.ViewObject)
        self.doc.recompute()

    def test_icon(self):
        icon = self.doc.getObject("Box").ViewObject.Proxy.getIcon()
        self.assertEqual(icon, paths.icon_path("DNurbs_FFD.svg"))
        self.assertTrue(os.path.isfile(icon))

    def test_saves_without_its_object_and_reopens(self):
        path = self.save_and_reopen()
        state = saved_python_states(path, "GuiDocument.xml")[("Box", "Proxy")]
        self.assertEqual(state, {"class": "ViewProviderUnitBox", "state_version": 1})
        vobj = self.doc.getObject("Box").ViewObject
        self.assertIsInstance(vobj.Proxy, ViewProviderUnitBox)
        self.assertIs(vobj.Proxy.Object, self.doc.getObject("Box"))  # attach() ran again

    def test_double_click_opens_the_task_panel(self):
        vobj = self.doc.getObject("Box").ViewObject
        self.assertTrue(vobj.Proxy.doubleClicked(vobj))
        process_events()
        self.assertTrue(FreeCADGui.Control.activeDialog())
        FreeCADGui.ActiveDocument.resetEdit()
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())


if __name__ == "__main__":
    unittest.main()
