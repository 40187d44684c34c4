# SPDX-License-Identifier: GPL-3.0-or-later
"""features/_checks.py: number properties checked with their names; NaN never passes."""

import math
import unittest

from DNurbsWorkbench.features._checks import RULES, require_number, require_numbers

from tests.support.documents import DocumentTestMixin


class TestRequireNumber(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.obj = self.doc.addObject("App::FeaturePython", "Part")
        self.obj.Label = "Bracket"
        self.obj.addProperty("App::PropertyFloat", "Offset", "Base", "fraction of a turn")
        self.obj.addProperty("App::PropertyLength", "Gap", "Base", "a length")

    def test_values_inside_the_rule_pass_and_are_returned(self):
        self.obj.Offset = 0.25
        self.assertEqual(require_number(self.obj, "Offset", "in [0, 1)"), 0.25)
        self.obj.Gap = 3.0
        self.assertEqual(require_number(self.obj, "Gap", "> 0"), 3.0)

    def test_the_message_names_the_feature_the_property_the_rule_and_the_value(self):
        self.obj.Offset = 1.5
        with self.assertRaises(ValueError) as caught:
            require_numbers(self.obj, {"Gap": ">= 0", "Offset": "in [0, 1)"})
        self.assertEqual(str(caught.exception), "Bracket: Offset must be in [0, 1) (it is 1.5)")

    def test_nan_and_infinity_fail_every_rule(self):
        for value in (math.nan, math.inf, -math.inf):
            self.obj.Offset = value
            for rule in RULES:
                with self.subTest(value=value, rule=rule):
                    with self.assertRaises(ValueError):
                        require_number(self.obj, "Offset", rule)

    def test_zero_is_refused_where_the_rule_says_so(self):
        self.obj.Offset = 0.0
        require_number(self.obj, "Offset", ">= 0")
        for rule in ("> 0", "finite and not 0"):
            with self.assertRaises(ValueError):
                require_number(self.obj, "Offset", rule)


if __name__ == "__main__":
    unittest.main()
