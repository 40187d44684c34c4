# SPDX-License-Identifier: GPL-3.0-or-later
"""What a FreeCAD user expects of every parametric feature, as one test mixin.

A feature's test module adds one class::

    class TestRoundContract(FeatureContractMixin, unittest.TestCase):
        edit = ("Radius", 2.0)                       # changes the shape
        bad_inputs = (("Radius", 25.0, "exceeds"),   # property, bad value, words of the message
                      ("Fullness", math.nan, "Fullness"),
                      (delete_base, "no Base"))      # or a function(test, obj), words
        def make(self):
            ...                                      # the feature in self.doc, recomputed

and gets the checks below: save -> close -> reopen -> recompute gives the same
shape and properties; editing an input (``input_edit``) recomputes the feature; an older file (a property missing) gains it on reopen;
undo and redo of a property change restore both shapes; bad input makes the
feature invalid with a message naming the problem and keeps the last shape;
every property has a tooltip; numbers in millimetres are lengths (units).
"""

import FreeCAD

import DNurbsWorkbench as dn

from .documents import DocumentTestMixin

LENGTH_TYPES = ("App::PropertyLength", "App::PropertyDistance")
# Plain number types that hold no unit: a tooltip in millimetres there is a missing unit.
UNITLESS_NUMBERS = ("App::PropertyFloat", "App::PropertyFloatConstraint")


def shape_fingerprint(shape):
    """What a user sees of a shape: its type, its topology counts, its volume (solids),
    area, edge length and bounding box."""
    box = shape.BoundBox
    return {"type": shape.ShapeType,
            "counts": (len(shape.Solids), len(shape.Faces), len(shape.Edges)),
            "volume": shape.Volume if shape.Solids else 0.0,
            "area": shape.Area,
            "length": shape.Length,
            "box": (box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax)}


def plain_value(value):
    """A property value as plain comparable Python (objects by name, vectors as tuples)."""
    if hasattr(value, "Value") and hasattr(value, "Unit"):
        return value.Value
    if isinstance(value, FreeCAD.Vector):
        return (value.x, value.y, value.z)
    if isinstance(value, FreeCAD.Placement):
        return plain_value(value.Base) + tuple(value.Rotation.Q)
    if hasattr(value, "TypeId") and hasattr(value, "Name"):
        return value.Name
    if isinstance(value, (list, tuple)):
        return [plain_value(v) for v in value]
    return value


class FeatureContractMixin(DocumentTestMixin):
    """Subclass with unittest.TestCase; implement ``make`` and set ``edit`` and
    ``bad_inputs`` (see the module docstring)."""

    #: (property, value): a change that changes the shape.
    edit = None
    #: (input object name, property, value): an edit of an input that changes the shape.
    input_edit = None
    #: (property, bad value, words of the message) or (function(test, obj), words).
    bad_inputs = ()
    #: False where messages name the element (Edge5) but not the feature.
    message_names_feature = True
    #: Relative tolerance of shape comparisons (volume, area, bounding box): a saved
    #: shape reopens from BREP text, which keeps 17 digits of each coordinate but not
    #: every derived quantity to the last bit.
    shape_tolerance = 1e-7

    def make(self):
        """The feature, made in ``self.doc`` and recomputed (valid)."""
        raise NotImplementedError

    # --- helpers -----------------------------------------------------------------
    def made(self):
        if not dn.solver.available():
            self.skipTest("solver not built")
        obj = self.make()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assertFalse(obj.Shape.isNull())
        return obj

    def declared(self, obj):
        """The (type, name, group, tooltip, default) rows of the feature's proxy."""
        return obj.Proxy.properties

    def property_values(self, obj):
        """{name: plain value} of the feature's own properties (Status and the
        results a recompute writes excepted)."""
        written = set(obj.Proxy.read_only)
        return {row[1]: plain_value(getattr(obj, row[1])) for row in self.declared(obj)
                if row[1] not in written}

    def assert_same_shape(self, shape, expected, context):
        seen = shape_fingerprint(shape)
        self.assertEqual(seen["type"], expected["type"], context)
        self.assertEqual(seen["counts"], expected["counts"], context)
        scale = max(1.0, max(abs(x) for x in expected["box"]))
        for key in ("volume", "area", "length"):
            self.assertLessEqual(abs(seen[key] - expected[key]),
                                 self.shape_tolerance * max(1.0, abs(expected[key])),
                                 f"{context}: {key} {seen[key]!r} != {expected[key]!r}")
        for a, b in zip(seen["box"], expected["box"]):
            self.assertLessEqual(abs(a - b), self.shape_tolerance * scale,
                                 f"{context}: bound box {seen['box']} != {expected['box']}")

    def assert_different_shape(self, shape, other, context):
        seen = shape_fingerprint(shape)
        changed = [k for k in ("volume", "area", "length", "box", "counts")
                   if seen[k] != other[k]]
        self.assertTrue(changed, f"{context}: the shape did not change")

    def reopened(self, obj):
        name = obj.Name
        self.save_and_reopen(f"{type(self).__name__}.FCStd")
        return self.doc.getObject(name)

    # --- the checks --------------------------------------------------------------
    def test_contract_save_reopen_recompute_keeps_shape_and_properties(self):
        obj = self.made()
        shape, values = shape_fingerprint(obj.Shape), self.property_values(obj)
        obj = self.reopened(obj)
        self.assert_same_shape(obj.Shape, shape, "as reopened")
        self.assertEqual(self.property_values(obj), values)
        obj.touch()
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assert_same_shape(obj.Shape, shape, "reopened and recomputed")
        self.assertEqual(self.property_values(obj), values)

    def test_contract_an_older_file_gains_the_missing_property(self):
        obj = self.made()
        row = next(r for r in reversed(self.declared(obj))
                   if isinstance(r[4], (bool, int, float, str)) and r[1] not in obj.Proxy.read_only)
        obj.removeProperty(row[1])
        obj = self.reopened(obj)
        self.assertIn(row[1], obj.PropertiesList)
        self.assertEqual(plain_value(getattr(obj, row[1])), row[4])
        self.assertEqual(obj.getGroupOfProperty(row[1]), row[2])

    def test_contract_editing_an_input_recomputes_the_feature(self):
        obj = self.made()
        before = shape_fingerprint(obj.Shape)
        name, prop, value = self.input_edit
        setattr(self.doc.getObject(name), prop, value)
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        self.assert_different_shape(obj.Shape, before, f"{name}.{prop} = {value!r}")

    def test_contract_undo_and_redo_of_a_property_change_restore_the_shapes(self):
        obj = self.made()
        name, value = self.edit
        self.doc.UndoMode = 1
        before, old = shape_fingerprint(obj.Shape), plain_value(getattr(obj, name))
        self.doc.openTransaction("edit " + name)
        setattr(obj, name, value)
        self.doc.recompute()
        self.doc.commitTransaction()
        self.assertTrue(obj.isValid(), obj.getStatusString())
        after = shape_fingerprint(obj.Shape)
        self.assert_different_shape(obj.Shape, before, f"{name} = {value!r}")
        self.doc.undo()
        self.assertEqual(plain_value(getattr(obj, name)), old)
        self.assert_same_shape(obj.Shape, before, "undone")
        self.doc.recompute()
        self.assert_same_shape(obj.Shape, before, "undone and recomputed")
        self.doc.redo()
        self.assertEqual(plain_value(getattr(obj, name)), plain_value(value))
        self.assert_same_shape(obj.Shape, after, "redone")

    def test_contract_bad_input_keeps_the_last_shape_and_names_the_problem(self):
        self.assertTrue(self.bad_inputs, "list at least one bad input")
        obj = self.made()
        good = shape_fingerprint(obj.Shape)
        # Property cases first: each is set back afterwards (also when its checks fail,
        # so that one gap does not hide the next); a function (deleting an input)
        # cannot be undone, so those run last.
        for case in sorted(self.bad_inputs, key=lambda c: callable(c[0])):
            with self.subTest(bad=case[:-1]):
                if callable(case[0]):
                    case[0](self, obj)
                    self.assert_failed_keeping(obj, good, case)
                    continue
                name, value = case[0], case[1]
                saved = getattr(obj, name)
                setattr(obj, name, value)
                try:
                    self.assert_failed_keeping(obj, good, case)
                finally:
                    setattr(obj, name, saved)
                    self.doc.recompute()
                self.assertTrue(obj.isValid(), obj.getStatusString())
                self.assert_same_shape(obj.Shape, good, f"{case[:-1]} set back")

    def assert_failed_keeping(self, obj, good, case):
        """Recompute: ``obj`` is invalid, its message holds the case's words (and the
        feature's label), and it keeps the shape ``good``."""
        self.assert_fails_with(obj, case[-1])
        if self.message_names_feature:
            self.assertIn(obj.Label, obj.getStatusString())
        self.assert_same_shape(obj.Shape, good, f"{case[:-1]}: last good shape")

    def test_contract_every_property_has_a_tooltip_and_results_are_read_only(self):
        obj = self.made()
        for type_name, name, group, tooltip, _ in self.declared(obj):
            with self.subTest(property=name):
                self.assertEqual(obj.getTypeIdOfProperty(name), type_name)
                self.assertEqual(obj.getGroupOfProperty(name), group)
                self.assertGreater(len(obj.getDocumentationOfProperty(name).strip()), 10)
        for name in obj.Proxy.read_only:
            self.assertIn("ReadOnly", obj.getEditorMode(name), f"{name} is a result: read-only")

    def test_contract_millimetres_are_lengths(self):
        obj = self.made()
        for type_name, name, _, tooltip, _ in self.declared(obj):
            if type_name in UNITLESS_NUMBERS:
                with self.subTest(property=name):
                    self.assertNotRegex(tooltip, r"\bmm\b",
                                        f"{name} is in mm: make it an App::PropertyLength")
            if type_name in LENGTH_TYPES:
                self.assertTrue(hasattr(getattr(obj, name), "Unit"), name)


def delete_object(name):
    """A bad input for ``bad_inputs``: the input object ``name`` is deleted."""
    def delete(test, obj):
        test.doc.removeObject(name)
    return delete
