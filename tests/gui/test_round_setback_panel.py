# SPDX-License-Identifier: GPL-3.0-or-later
"""The round task panel's Setback field: set on a box corner, previewed, written to the
feature in the panel's one transaction."""

import unittest

import FreeCAD
import FreeCADGui

from tests.gui.test_round_command import RoundCommandTestCase
from tests.support.gui import process_events


class TestRoundSetbackPanel(RoundCommandTestCase):

    def test_setback_field(self):
        obj = self.run_command()
        panel = obj.ViewObject.Proxy.panel
        self.assertEqual(panel.setback.value(), 0.0)
        self.assertIn("further back", panel.setback.toolTip())
        corner = FreeCAD.Vector(20, 0, 20)
        names = ["Edge%d" % (i + 1) for i, e in enumerate(self.box.Shape.Edges)
                 if any((v.Point - corner).Length < 1e-9 for v in e.Vertexes)]
        for name in names:
            if name not in panel.edge_names():
                panel.toggle_edge(name)
        panel.radius.setValue(3.0)
        panel.setback.setValue(1.5)
        self.assertTrue(panel.apply(), obj.Status)
        self.assertIn("2 corner patch", obj.Status)
        self.assertTrue(panel.accept())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertEqual(float(obj.Setback), 1.5)
        self.assertTrue(obj.Shape.isValid())
        self.assertEqual(len(obj.Shape.Faces), 11)


if __name__ == "__main__":
    unittest.main()
