# SPDX-License-Identifier: GPL-3.0-or-later
"""InitGui.py and gui/commands.py in the real FreeCAD window: the workbench and its commands."""

import os
import unittest

import FreeCADGui

from DNurbsWorkbench import paths
from DNurbsWorkbench.gui import commands

from tests.support.gui import WORKBENCH, activate_workbench


class TestWorkbench(unittest.TestCase):

    def test_listed(self):
        self.assertIn(WORKBENCH, FreeCADGui.listWorkbenches())

    def test_activates(self):
        activate_workbench()
        self.assertEqual(FreeCADGui.activeWorkbench().name(), WORKBENCH)

    def test_has_an_icon_and_a_tooltip(self):
        workbench = FreeCADGui.listWorkbenches()[WORKBENCH]
        self.assertTrue(os.path.isfile(workbench.Icon), workbench.Icon)
        self.assertTrue(workbench.ToolTip.strip())
        self.assertEqual(workbench.MenuText, "DNurbs")

    def test_toolbar_and_menu_hold_every_command(self):
        workbench = activate_workbench()
        self.assertEqual(workbench.getToolbarItems()["DNurbs"], commands.command_ids())
        if commands.command_ids():  # FreeCAD makes no menu for an empty list
            self.assertIn("DNurbs", workbench.listMenus())


class TestCommands(unittest.TestCase):
    """Every command of the registry, so commands added later are checked too."""

    def setUp(self):
        activate_workbench()

    def test_registry_entries_are_distinct_dnurbs_ids(self):
        ids = commands.command_ids()
        self.assertEqual(len(ids), len(set(ids)))
        for command_id in ids:
            self.assertTrue(command_id.startswith("DNurbs_"), command_id)

    def test_every_command_is_registered_with_icon_and_tooltip(self):
        registered = FreeCADGui.listCommands()
        for command_id in commands.command_ids():
            with self.subTest(command=command_id):
                self.assertIn(command_id, registered)
                info = FreeCADGui.Command.get(command_id).getInfo()
                self.assertTrue(info["toolTip"].strip())
                self.assertTrue(info["menuText"].strip())
                pixmap = info["pixmap"]
                self.assertTrue(os.path.isfile(pixmap), pixmap)
                self.assertEqual(os.path.dirname(pixmap), paths.ICONS_DIR)

    def test_unknown_command_id(self):
        with self.assertRaises(KeyError):
            commands.command_class("DNurbs_NoSuchThing")


if __name__ == "__main__":
    unittest.main()
