# SPDX-License-Identifier: GPL-3.0-or-later
"""Helpers for tests that run inside the FreeCAD window (tests/gui/)."""

import FreeCADGui

from .documents import DocumentTestMixin

WORKBENCH = "DNurbsWB"


def activate_workbench():
    FreeCADGui.activateWorkbench(WORKBENCH)
    return FreeCADGui.activeWorkbench()


def process_events():
    from PySide2 import QtWidgets

    QtWidgets.QApplication.processEvents()


def ink_fraction(png_path):
    """Share of the pixels of a PNG that are not (nearly) white, read with Qt."""
    from PySide2 import QtGui

    image = QtGui.QImage(png_path)
    if image.isNull():
        raise ValueError(f"{png_path}: not a readable image")
    inked = 0
    for y in range(0, image.height()):
        for x in range(0, image.width()):
            color = image.pixelColor(x, y)
            if min(color.red(), color.green(), color.blue()) < 235:
                inked += 1
    return inked / float(image.width() * image.height())


def close_panel():
    """Close the open task panel, if any, and let Qt finish closing it."""
    if FreeCADGui.Control.activeDialog():
        FreeCADGui.Control.closeDialog()
    process_events()


class CommandTestMixin(DocumentTestMixin):
    """unittest.TestCase mixin for the tests of a command and its task panel: the
    workbench is active, ``self.doc`` is a fresh document, nothing is selected, and a
    task panel a test leaves open is closed before the document is."""

    def setUp(self):
        activate_workbench()
        super().setUp()
        FreeCADGui.Selection.clearSelection()
        self.addCleanup(close_panel)

    def select_and_run(self, command, *selection):
        """Select each item ("Name" or ("Name", "Face1")) of self.doc, run ``command``."""
        for item in selection:
            name, sub = (item, "") if isinstance(item, str) else item
            FreeCADGui.Selection.addSelection(self.doc.Name, name, sub)
        FreeCADGui.runCommand(command)
        process_events()

    def objects_named(self, prefix):
        """The document's objects whose names start with ``prefix`` ("Round", "Round001")."""
        return [o for o in self.doc.Objects if o.Name.startswith(prefix)]
