# SPDX-License-Identifier: GPL-3.0-or-later
"""The non-GUI DNurbs test suite, registered in FreeCAD.__unit_test__ by Init.py.

``freecadcmd -t tests.freecad_suite`` runs every ``tests/**/test_*.py`` except those
under ``tests/gui/`` (which need the FreeCAD window: tests/gui_runner.py). New test
modules are picked up without being listed anywhere. One module alone:
``freecadcmd -t tests.features.test_state`` (inside the sandbox: ``make test-one``).
"""

import os
import unittest

TESTS_DIR = os.path.dirname(os.path.abspath(__file__))
GUI_ONLY = {"gui"}
NOT_TESTS = {"__pycache__", "support"}


def test_module_names(tests_dir=TESTS_DIR, package="tests"):
    """Dotted names of the non-GUI test modules, sorted."""
    names = []
    for directory, subdirs, files in os.walk(tests_dir):
        relative = os.path.relpath(directory, tests_dir)
        parts = [] if relative == "." else relative.split(os.sep)
        if parts[:1] and parts[0] in GUI_ONLY:
            subdirs[:] = []
            continue
        subdirs[:] = sorted(d for d in subdirs if d not in NOT_TESTS)
        for name in sorted(files):
            if name.startswith("test_") and name.endswith(".py"):
                names.append(".".join([package] + parts + [name[:-3]]))
    return sorted(names)


def _failed_import(name, error):
    """A test that fails with the import error, so a broken module cannot go unnoticed."""
    def test(self):
        raise error
    case = type("ImportFailed", (unittest.TestCase,), {"test_import_" + name.replace(".", "_"): test})
    return case("test_import_" + name.replace(".", "_"))


def load_tests(loader, standard_tests, pattern):
    suite = unittest.TestSuite()
    for name in test_module_names():
        try:
            suite.addTests(loader.loadTestsFromName(name))
        except Exception as error:  # any import-time failure must fail the run
            suite.addTest(_failed_import(name, error))
    return suite
