# SPDX-License-Identifier: GPL-3.0-or-later
"""Temporary FreeCAD documents for tests: created, saved, reopened, always closed."""

import base64
import json
import os
import re
import zipfile

import FreeCAD

from .paths import scratch_dir


class DocumentTestMixin:
    """unittest.TestCase mixin: ``self.doc`` is a fresh document, closed after the test."""

    def setUp(self):
        super().setUp()
        self.doc = FreeCAD.newDocument("DNurbsTest")
        self.addCleanup(self._close_all)
        self._opened = [self.doc.Name]

    def _close_all(self):
        for name in self._opened:
            if name in FreeCAD.listDocuments():
                FreeCAD.closeDocument(name)

    def save_and_reopen(self, file_name="test.FCStd"):
        """Save self.doc, close it, open the file again; self.doc becomes the reopened one."""
        path = os.path.join(scratch_dir("doc-"), file_name)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        self._opened.append(self.doc.Name)
        return path

    def assert_fails_with(self, obj, *fragments):
        """Recompute: ``obj`` must be invalid, its message must hold every fragment and its
        Status say "failed: " with the first one."""
        self.doc.recompute()
        self.assertFalse(obj.isValid(), "the feature recomputed although its input is bad")
        message = obj.getStatusString()
        for fragment in fragments:
            self.assertIn(fragment, message)
        self.assertTrue(obj.Status.startswith("failed: "), obj.Status)
        self.assertIn(fragments[0], obj.Status)


def saved_python_states(path, file_name="Document.xml"):
    """{(object name, property name): decoded JSON} of every Python object property
    (Proxy and the like) saved in the FCStd file at ``path``: the document objects'
    from Document.xml, the view providers' from GuiDocument.xml."""
    with zipfile.ZipFile(path) as archive:
        xml = archive.read(file_name).decode("utf-8")
    states = {}
    for obj in re.finditer(r'<(Object|ViewProvider) name="([^"]+)"[^>]*>(.*?)</\1>', xml, re.S):
        for prop in re.finditer(r'<Property name="([^"]+)" type="App::PropertyPythonObject"'
                                r'.*?<Python value="([^"]*)" encoded="(yes|no)"', obj.group(3), re.S):
            raw = prop.group(2)
            text = base64.b64decode(raw).decode("utf-8") if prop.group(3) == "yes" else raw
            states[(obj.group(2), prop.group(1))] = json.loads(text)
    return states
