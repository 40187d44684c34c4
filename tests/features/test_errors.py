# SPDX-License-Identifier: GPL-3.0-or-later
"""features/_errors.py: input errors leave execute() as one clear line, bugs keep tracebacks."""

import os
import subprocess
import sys
import textwrap
import unittest

import Part

from DNurbsWorkbench.features._errors import feature_errors
from DNurbsWorkbench.features._state import StateMixin

from tests.support.documents import DocumentTestMixin
from tests.support.paths import scratch_dir

_UNSET = object()


class BoxOrError(StateMixin):
    """A unit box, or the error named by the Fail property."""

    def __init__(self, obj):
        obj.Proxy = self
        obj.addProperty("App::PropertyString", "Fail", "Test")

    def execute(self, obj):
        with feature_errors(obj):
            if obj.Fail == "input":
                raise ValueError(f"{obj.Label}: width must be > 0 mm (got -2 mm)")
            if obj.Fail == "bug":
                raise RuntimeError("an internal bug")
        obj.Shape = Part.makeBox(1, 1, 1)


class TestInputErrors(DocumentTestMixin, unittest.TestCase):

    def setUp(self):
        super().setUp()
        self.limit_before = getattr(sys, "tracebacklimit", _UNSET)
        self.obj = self.doc.addObject("Part::FeaturePython", "Box")
        BoxOrError(self.obj)
        self.doc.recompute()
        self.assertAlmostEqual(self.obj.Shape.Volume, 1.0)

    def assert_limit_restored(self):
        self.assertIs(getattr(sys, "tracebacklimit", _UNSET), self.limit_before)

    def test_document_recompute_marks_invalid_with_the_message(self):
        self.obj.Fail = "input"
        self.doc.recompute()
        self.assertFalse(self.obj.isValid())
        self.assertEqual(self.obj.getStatusString(), "Box: width must be > 0 mm (got -2 mm)")
        self.assertAlmostEqual(self.obj.Shape.Volume, 1.0)  # the last good shape stays
        self.assert_limit_restored()

    def test_object_recompute_restores_the_limit_too(self):
        self.obj.Fail = "input"
        self.obj.recompute()
        self.assertIn("width must be > 0", self.obj.getStatusString())
        self.assert_limit_restored()

    def test_fixing_the_input_recovers(self):
        self.obj.Fail = "input"
        self.doc.recompute()
        self.obj.Fail = ""
        self.doc.recompute()
        self.assertTrue(self.obj.isValid())

    def test_direct_call_raises_with_traceback(self):
        self.obj.Fail = "input"
        try:  # not assertRaises: it drops the traceback this test looks at
            self.obj.Proxy.execute(self.obj)
        except ValueError as error:
            self.assertIsNotNone(error.__traceback__)
        else:
            self.fail("execute() did not raise")
        self.assert_limit_restored()


SCRIPT = """
import FreeCAD, Part, sys
from DNurbsWorkbench.features._errors import feature_errors

class P:
    def __init__(self, obj, kind):
        obj.Proxy = self
        self.kind = kind
    def execute(self, obj):
        with feature_errors(obj):
            if self.kind == "input":
                raise ValueError("INPUT-MESSAGE")
            raise KeyError("BUG-MESSAGE")

doc = FreeCAD.newDocument()
P(doc.addObject("Part::FeaturePython", "A"), "input")
doc.recompute()
print("LIMIT-AFTER-INPUT", getattr(sys, "tracebacklimit", "unset"), flush=True)
P(doc.addObject("Part::FeaturePython", "B"), "bug")
doc.recompute()
"""


class TestWhatFreeCADPrints(unittest.TestCase):
    """In a separate freecadcmd, whose output this test reads (and the run's logs never see)."""

    def run_script(self, text):
        path = os.path.join(scratch_dir("errors-"), "recompute_errors.py")
        with open(path, "w") as f:
            f.write(textwrap.dedent(text))
        done = subprocess.run(["freecadcmd", path], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=120)
        return done.stdout

    def test_input_error_is_one_line_and_a_bug_keeps_its_traceback(self):
        output = self.run_script(SCRIPT)
        before_bug, _, after_input = output.partition("LIMIT-AFTER-INPUT")
        self.assertIn("INPUT-MESSAGE", before_bug)
        self.assertNotIn("Traceback", before_bug)
        self.assertTrue(after_input.startswith(" unset"), after_input[:40])
        self.assertIn("BUG-MESSAGE", after_input)
        self.assertIn("Traceback", after_input)


if __name__ == "__main__":
    unittest.main()
