# SPDX-License-Identifier: GPL-3.0-or-later
"""The convert module imports in a fresh /usr/bin/python3 where FreeCAD has
not been imported yet (importing Part first would crash the process)."""

import os
import subprocess
import unittest

from .support import ROOT

PYTHON = "/usr/bin/python3"
SCRIPT = """
import importlib, importlib.machinery, importlib.util, sys
sys.path.extend(p for p in ("/usr/lib/freecad/lib", "/usr/lib/freecad-python3/lib"))
spec = importlib.machinery.ModuleSpec("fresh_pkg", None, is_package=True)
spec.submodule_search_locations = [sys.argv[1]]
sys.modules["fresh_pkg"] = importlib.util.module_from_spec(spec)
convert = importlib.import_module("fresh_pkg.convert")
print(len(convert.curve_arrays(convert.make_bspline_curve(
    [[0, 0, 0], [1, 1, 0], [2, 0, 0]], None, [0, 0, 0, 1, 1, 1], 2))["poles"]))
"""


@unittest.skipUnless(os.path.exists(PYTHON), "needs /usr/bin/python3")
class TestFreshImport(unittest.TestCase):

    def test_import_without_freecad_loaded(self):
        result = subprocess.run([PYTHON, "-c", SCRIPT, os.path.join(ROOT, "DNurbsWorkbench")],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout.strip().splitlines()[-1], "3")


if __name__ == "__main__":
    unittest.main()
