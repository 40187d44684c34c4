# SPDX-License-Identifier: GPL-3.0-or-later
"""Helpers for tests that run inside the FreeCAD window (tests/gui/)."""

import FreeCADGui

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
