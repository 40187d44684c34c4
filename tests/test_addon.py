# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on as FreeCAD 0.20 sees it: package.xml, Init.py, the Mod folder link."""

import os
import unittest
import xml.etree.ElementTree as ElementTree

import FreeCAD

from tests.support.paths import ROOT_DIR

PACKAGE_XML = os.path.join(ROOT_DIR, "package.xml")
NS = {"p": "https://wiki.freecad.org/Package_Metadata"}


class TestPackageXml(unittest.TestCase):
    """The fields that decide whether 0.20 and the Addon Manager load the workbench."""

    @classmethod
    def setUpClass(cls):
        cls.metadata = FreeCAD.Metadata(PACKAGE_XML)
        cls.root = ElementTree.parse(PACKAGE_XML).getroot()

    def workbench(self):
        workbenches = self.metadata.Content["workbench"]
        self.assertEqual(len(workbenches), 1)
        return workbenches[0]

    def test_names_and_licence(self):
        self.assertEqual(self.metadata.Name, "DNurbs")
        self.assertTrue(self.metadata.Description.strip())
        self.assertTrue(self.metadata.Version)
        self.assertEqual([lic["name"] for lic in self.metadata.License], ["GPL-3.0-or-later"])
        self.assertTrue(os.path.isfile(os.path.join(ROOT_DIR, "LICENSE")))
        self.assertTrue(all(m["email"] for m in self.metadata.Maintainer))
        self.assertIn("repository", [url["type"] for url in self.metadata.Urls])

    def test_workbench_entry_points_at_top_level_init(self):
        # Without <subdirectory>./</subdirectory> 0.20 looks for Init.py in a folder
        # named after the workbench and silently never runs ours.
        self.assertEqual(self.workbench().Subdirectory, "./")
        self.assertTrue(os.path.isfile(os.path.join(ROOT_DIR, "Init.py")))
        self.assertTrue(os.path.isfile(os.path.join(ROOT_DIR, "InitGui.py")))

    def test_workbench_class_name(self):
        classname = self.workbench().Classname
        self.assertTrue(classname.startswith("DNurbs"))
        # A class named like the package would shadow it where InitGui.py runs.
        self.assertNotEqual(classname, "DNurbsWorkbench")
        with open(os.path.join(ROOT_DIR, "InitGui.py")) as f:
            self.assertIn(f"class {classname}(", f.read())

    def test_supports_freecad_0_20(self):
        self.assertEqual(self.metadata.FreeCADMin, "0.20.0")
        self.assertTrue(self.metadata.supportsCurrentFreeCAD())
        self.assertTrue(self.workbench().supportsCurrentFreeCAD())

    def test_icons_exist(self):
        self.assertTrue(os.path.isfile(os.path.join(ROOT_DIR, self.metadata.Icon)))
        self.assertTrue(os.path.isfile(os.path.join(ROOT_DIR, self.workbench().Icon)))

    def test_spdx_comment(self):
        with open(PACKAGE_XML) as f:
            self.assertIn("SPDX-License-Identifier: GPL-3.0-or-later", f.read(300))


class TestStartUp(unittest.TestCase):
    """What Init.py did when this freecadcmd started."""

    def test_suite_is_registered(self):
        self.assertIn("tests.freecad_suite", FreeCAD.__unit_test__)

    def test_loaded_from_the_user_mod_folder(self):
        # The run's sandbox links the checkout as <user data>/Mod/DNurbs.
        import DNurbsWorkbench

        mod_dir = os.path.join(FreeCAD.getUserAppDataDir(), "Mod")
        link = os.path.join(mod_dir, "DNurbs")
        self.assertEqual(os.path.realpath(link), os.path.realpath(ROOT_DIR))
        self.assertEqual(os.path.realpath(os.path.dirname(DNurbsWorkbench.__file__)),
                         os.path.realpath(os.path.join(ROOT_DIR, "DNurbsWorkbench")))


if __name__ == "__main__":
    unittest.main()
