# SPDX-License-Identifier: GPL-3.0-or-later
"""The shipped rounding sample (resources/samples/round_bracket.brep) is its builder's part."""

import os
import unittest

import Part

from tests.geometry.corpus import bracket_edges, build_round_bracket

SAMPLE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "resources", "samples", "round_bracket.brep")


class TestBracketSample(unittest.TestCase):
    def test_file_matches_builder(self):
        shipped = Part.read(SAMPLE)
        built = build_round_bracket()
        self.assertTrue(shipped.isValid())
        self.assertEqual(len(shipped.Solids), 1)
        self.assertEqual(len(shipped.Faces), len(built.Faces))
        self.assertEqual(len(shipped.Edges), len(built.Edges))
        self.assertAlmostEqual(shipped.Volume, built.Volume, delta=1e-9 * built.Volume)
        self.assertAlmostEqual(shipped.Area, built.Area, delta=1e-9 * built.Area)
        self.assertEqual(bracket_edges(shipped), bracket_edges(built))


if __name__ == "__main__":
    unittest.main()
