# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbsWorkbench/__init__.py: a cheap import with lazily loaded public names."""

import glob
import json
import os
import re
import subprocess
import unittest

import DNurbsWorkbench as dn

from tests.support.paths import FREECAD_LIB_DIR, ROOT_DIR, SYSTEM_PYTHON

HEAVY_MODULES = ("FreeCADGui", "PySide2", "numpy", "scipy", "DNurbsWorkbench._dnurbs",
                 "DNurbsWorkbench.solver", "DNurbsWorkbench.gui")


def modules_after_import():
    """The modules a fresh /usr/bin/python3 holds after `import DNurbsWorkbench`."""
    code = ("import sys, json; sys.path.insert(0, %r); import DNurbsWorkbench; "
            "print(json.dumps(sorted(sys.modules)))" % ROOT_DIR)
    out = subprocess.run([SYSTEM_PYTHON, "-c", code], capture_output=True, text=True, check=True)
    return set(json.loads(out.stdout))


class TestCheapImport(unittest.TestCase):

    def test_import_pulls_in_nothing_heavy(self):
        loaded = modules_after_import()
        self.assertIn("DNurbsWorkbench", loaded)
        self.assertEqual([m for m in HEAVY_MODULES if m in loaded], [])


def modules_importing_part_first(folder="geometry"):
    """Dotted names of the modules of DNurbsWorkbench/<folder> whose first import of a
    FreeCAD module is Part (or Mesh, Points) rather than FreeCAD itself."""
    first_import = re.compile(r"^(?:import|from) (FreeCAD|Part|Mesh|Points)\b", re.M)
    names = []
    for path in sorted(glob.glob(os.path.join(ROOT_DIR, "DNurbsWorkbench", folder, "*.py"))):
        with open(path, encoding="utf-8") as source:
            found = first_import.search(source.read())
        if found and found.group(1) != "FreeCAD":
            names.append("DNurbsWorkbench.%s.%s" % (folder, os.path.basename(path)[:-3]))
    return names


class TestImportOrder(unittest.TestCase):
    """From plain /usr/bin/python3, importing Part before FreeCAD segfaults; the
    geometry package imports FreeCAD first, so each of its modules imports alone."""

    def test_geometry_modules_import_from_plain_python(self):
        names = modules_importing_part_first()
        self.assertTrue(names, "no module imports Part first: the check has nothing to test")
        for name in names:
            with self.subTest(module=name):
                code = ("import sys; sys.path.append(%r); sys.path.insert(0, %r); import %s"
                        % (FREECAD_LIB_DIR, ROOT_DIR, name))
                done = subprocess.run([SYSTEM_PYTHON, "-c", code], capture_output=True, text=True)
                self.assertEqual(done.returncode, 0, done.stderr[-2000:])


class TestLazyExports(unittest.TestCase):

    def test_dir_lists_every_export(self):
        self.assertTrue(set(dn._EXPORTS) <= set(dir(dn)))
        self.assertEqual(dn.__all__, sorted(dn._EXPORTS))

    def test_unknown_name_is_an_attribute_error(self):
        with self.assertRaises(AttributeError):
            dn.no_such_function  # noqa: B018 (the access is the test)
        self.assertFalse(hasattr(dn, "no_such_function"))

    def test_every_export_resolves(self):
        for name, (module_name, attribute) in dn._EXPORTS.items():
            with self.subTest(name=name):
                value = getattr(dn, name)
                if attribute is None:
                    self.assertEqual(value.__name__, "DNurbsWorkbench" + module_name)
                else:
                    self.assertTrue(callable(value))


if __name__ == "__main__":
    unittest.main()
