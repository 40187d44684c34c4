# SPDX-License-Identifier: GPL-3.0-or-later
"""tests/freecad_suite.py: every non-GUI test module is collected, broken ones fail."""

import os
import sys
import unittest

from tests import freecad_suite
from tests.support.paths import scratch_dir


def write(path, text=""):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


class TestCollection(unittest.TestCase):

    def setUp(self):
        self.top = scratch_dir("suite-")
        self.tests = os.path.join(self.top, "fake_tests")
        for rel in ("__init__.py", "test_top.py", "solver/__init__.py", "solver/test_model.py",
                    "solver/deep/__init__.py", "solver/deep/test_deep.py", "solver/helper.py",
                    "gui/__init__.py", "gui/test_window.py", "support/test_not_a_test.py"):
            write(os.path.join(self.tests, rel))

    def test_collects_all_but_gui_and_support(self):
        names = freecad_suite.test_module_names(self.tests, "fake_tests")
        self.assertEqual(names, ["fake_tests.solver.deep.test_deep", "fake_tests.solver.test_model",
                                 "fake_tests.test_top"])

    def test_real_tree_includes_this_module(self):
        self.assertIn("tests.test_freecad_suite", freecad_suite.test_module_names())
        self.assertFalse([n for n in freecad_suite.test_module_names() if n.startswith("tests.gui")])

    def test_a_module_that_cannot_import_becomes_a_failing_test(self):
        # ImportError: unittest makes the failing test itself; anything else: the suite does.
        write(os.path.join(self.tests, "test_missing.py"), "import no_such_module_here\n")
        write(os.path.join(self.tests, "test_broken.py"), "raise RuntimeError('broken at import')\n")
        write(os.path.join(self.tests, "test_fine.py"),
              "import unittest\nclass T(unittest.TestCase):\n    def test_x(self): pass\n")
        sys.path.insert(0, self.top)
        try:
            suite = unittest.TestSuite()
            loader = unittest.TestLoader()
            for name in ("fake_tests.test_missing", "fake_tests.test_broken", "fake_tests.test_fine"):
                try:
                    suite.addTests(loader.loadTestsFromName(name))
                except Exception as error:
                    suite.addTest(freecad_suite._failed_import(name, error))
            result = unittest.TestResult()
            suite.run(result)
        finally:
            sys.path.remove(self.top)
            for name in [m for m in sys.modules if m.startswith("fake_tests")]:
                del sys.modules[name]
        self.assertEqual(result.testsRun, 3)
        self.assertEqual(len(result.errors), 2)
        messages = " ".join(text for _, text in result.errors)
        self.assertIn("no_such_module_here", messages)
        self.assertIn("broken at import", messages)


if __name__ == "__main__":
    unittest.main()
