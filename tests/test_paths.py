# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbsWorkbench/paths.py: resources are found from the package, not from __file__ of Init.py."""

import os
import unittest

from DNurbsWorkbench import paths

from tests.support.paths import ROOT_DIR


class TestPaths(unittest.TestCase):

    def test_root_is_the_checkout(self):
        self.assertEqual(os.path.realpath(paths.ROOT_DIR), os.path.realpath(ROOT_DIR))

    def test_workbench_icon(self):
        self.assertTrue(os.path.isfile(paths.icon_path("DNurbsWorkbench.svg")))

    def test_icon_and_sample_folders(self):
        self.assertEqual(os.path.dirname(paths.icon_path("x.svg")), paths.ICONS_DIR)
        self.assertEqual(os.path.dirname(paths.sample_path("x.brep")), paths.SAMPLES_DIR)
        self.assertTrue(os.path.isdir(paths.ICONS_DIR))


if __name__ == "__main__":
    unittest.main()
