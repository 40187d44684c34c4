# SPDX-License-Identifier: GPL-3.0-or-later
"""Telling the user that something cannot be done: one message box, one report line."""

import FreeCAD


def show_error(title, text):
    """A modal error box over the main window, and the same text in the report view."""
    import FreeCADGui
    from PySide2 import QtWidgets

    FreeCAD.Console.PrintError(f"{title}: {text}\n")
    QtWidgets.QMessageBox.critical(FreeCADGui.getMainWindow(), title, text)
