# SPDX-License-Identifier: GPL-3.0-or-later
"""features/_properties.py: a property table added to new objects and to old files."""

import unittest

from DNurbsWorkbench.features._properties import (EDITOR_HIDDEN, EDITOR_READ_ONLY, PropertyTable,
                                                  add_properties)

from tests.support.documents import DocumentTestMixin

ROWS = (
    ("App::PropertyLength", "Gap", "Shape", "Gap between the parts", 2.5),
    ("App::PropertyEnumeration", "Side", "Shape", "Which side is kept", "Right"),
    ("App::PropertyIntegerConstraint", "Count", "Shape", "How many copies", (3, 1, 9, 1)),
    ("App::PropertyString", "Notes", "Shape", "Kept out of sight", ""),
    ("App::PropertyString", "Status", "Status", "What the last recompute did", ""),
)


class Table(PropertyTable):
    properties = ROWS
    enumerations = {"Side": ["Left", "Right"]}
    hidden = ("Notes",)


class TestAddProperties(DocumentTestMixin, unittest.TestCase):

    def feature(self):
        return self.doc.addObject("Part::FeaturePython", "Thing")

    def test_new_object_gets_every_row_with_its_default(self):
        obj = self.feature()
        Table(obj)
        self.assertEqual(obj.getTypeIdOfProperty("Gap"), "App::PropertyLength")
        self.assertEqual(obj.Gap.Value, 2.5)
        self.assertEqual(obj.getEnumerationsOfProperty("Side"), ["Left", "Right"])
        self.assertEqual(obj.Side, "Right")
        self.assertEqual(obj.Count, 3)
        self.assertEqual(obj.getDocumentationOfProperty("Gap"), "Gap between the parts")
        self.assertEqual(obj.getGroupOfProperty("Status"), "Status")
        self.assertIn("ReadOnly", obj.getEditorMode("Status"))
        self.assertIn("Hidden", obj.getEditorMode("Notes"))
        self.assertEqual((EDITOR_READ_ONLY, EDITOR_HIDDEN), (1, 2))

    def test_existing_values_stay_and_only_missing_rows_are_added(self):
        obj = self.feature()
        obj.addProperty("App::PropertyString", "Notes", "Shape", "old")
        obj.Notes = "kept"
        added = add_properties(obj, ROWS, {"Side": ["Left", "Right"]})
        self.assertEqual(added, ["Gap", "Side", "Count", "Status"])
        self.assertEqual(obj.Notes, "kept")
        self.assertEqual(add_properties(obj, ROWS, {"Side": ["Left", "Right"]}), [])

    def test_a_float_that_became_a_length_keeps_its_value(self):
        obj = self.feature()
        obj.addProperty("App::PropertyFloat", "Gap", "Shape", "old tooltip")
        obj.Gap = 0.75
        add_properties(obj, ROWS, {"Side": ["Left", "Right"]})
        self.assertEqual(obj.getTypeIdOfProperty("Gap"), "App::PropertyLength")
        self.assertEqual(obj.Gap.Value, 0.75)
        self.assertEqual(obj.getDocumentationOfProperty("Gap"), "Gap between the parts")

    def test_restored_file_gains_the_rows_added_since(self):
        obj = self.feature()
        Table(obj)
        obj.removeProperty("Count")
        self.save_and_reopen()
        obj = self.doc.getObject("Thing")
        self.assertEqual(obj.Count, 3)
        self.assertEqual(obj.Gap.Value, 2.5)


if __name__ == "__main__":
    unittest.main()
