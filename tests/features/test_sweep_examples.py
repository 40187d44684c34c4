# SPDX-License-Identifier: GPL-3.0-or-later
"""resources/samples/cross_section_figures.py: the paper's Figs. 4-6 build, as documented,
into valid features with the paper's control point counts; and the scripting names."""

import importlib.util
import os
import unittest

import DNurbsWorkbench as dn
from DNurbsWorkbench import paths
from DNurbsWorkbench.geometry import sweep as sweep_module, swing as swing_module

from tests.support.documents import DocumentTestMixin

SCRIPT = os.path.join(paths.SAMPLES_DIR, "cross_section_figures.py")
COUNTS = {"Fig4": "6 x 5 = 30 control points", "Fig5": "7 x 7 = 49 control points",
          "Fig6": "5 x 7 = 35 control points"}


def load_script():
    spec = importlib.util.spec_from_file_location("cross_section_figures_under_test", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # defines the figures; builds nothing at import
    return module


class TestFigureExamples(DocumentTestMixin, unittest.TestCase):

    def test_every_variant_is_a_valid_solid_with_the_papers_net(self):
        made = load_script().build(self.doc)
        self.assertEqual(sorted(made), sorted(COUNTS))
        for figure, objs in made.items():
            self.assertEqual(len(objs), 4)
            for obj in objs:
                self.assertTrue(obj.isValid(), "%s: %s" % (obj.Label, obj.getStatusString()))
                self.assertIn(COUNTS[figure], obj.Status)
                self.assertEqual(obj.Shape.ShapeType, "Solid")
                self.assertTrue(obj.Shape.isValid())
            for pulled in objs[1:]:  # (b)-(d) are deformed by their spring
                self.assertIn("largest spring gap", pulled.Status)
                self.assertNotEqual(pulled.Shape.Volume, objs[0].Shape.Volume)

    def test_scripting_names(self):
        self.assertIs(dn.sweep, sweep_module.sweep)
        self.assertIs(dn.swing, swing_module.swing)
        self.assertTrue(callable(dn.makeSweep) and callable(dn.makeSwing))


if __name__ == "__main__":
    unittest.main()
