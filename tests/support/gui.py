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


def isometric_view_ink(name):
    """Ink fraction of the active 3D view, isometric and fitted, saved as name.png
    (400 x 300) in a scratch folder: is the shape actually drawn?"""
    import os

    import FreeCADGui

    from .paths import scratch_dir

    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    path = os.path.join(scratch_dir("view-"), name + ".png")
    view.saveImage(path, 400, 300, "White")
    return ink_fraction(path)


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


class PanelContractMixin(CommandTestMixin):
    """What every feature's task panel and view provider must do, for a feature made by
    ``make()`` (a script, as in tests/features/test_feature_contracts.py) with the
    shape-changing ``edit`` = (property, value):

    - double-click opens the panel in its own transaction; a change made while it is
      open (as the panel's Apply makes it) is undone by Cancel, shape and all;
    - OK with a bad input keeps the panel open and says why, once;
    - the view provider reopens from a saved file with its class and icon, and the
      reopened feature can be edited again.
    """

    edit = None
    #: (property, bad value, words of the message), a property the panel's form does not
    #: write back (the form would set it right again); by default the first of bad_inputs.
    panel_bad_input = None
    bad_inputs = ()

    def make(self):
        raise NotImplementedError

    def open_panel(self, obj):
        self.assertTrue(obj.ViewObject.Proxy.doubleClicked(obj.ViewObject))
        process_events()
        self.assertTrue(FreeCADGui.Control.activeDialog())
        return obj.ViewObject.Proxy.panel

    def test_panel_cancel_undoes_the_changes_made_while_it_was_open(self):
        from .feature_contract import plain_value, shape_fingerprint

        obj = self.make()
        before, name = shape_fingerprint(obj.Shape), self.edit[0]
        old = plain_value(getattr(obj, name))
        undo_count = self.doc.UndoCount
        panel = self.open_panel(obj)
        setattr(obj, name, self.edit[1])
        self.doc.recompute()
        self.assertNotEqual(shape_fingerprint(obj.Shape), before)
        self.assertTrue(panel.reject())
        process_events()
        self.assertFalse(FreeCADGui.Control.activeDialog())
        self.assertEqual(plain_value(getattr(obj, name)), old)
        self.assertEqual(shape_fingerprint(obj.Shape), before)
        self.assertEqual(self.doc.UndoCount, undo_count)

    def test_panel_ok_with_bad_input_stays_open_and_says_why(self):
        from unittest import mock

        obj = self.make()
        name, value, words = self.panel_bad_input or next(
            case for case in self.bad_inputs if not callable(case[0]))
        panel = self.open_panel(obj)
        setattr(obj, name, value)
        with mock.patch("DNurbsWorkbench.gui.transaction_panel.show_error") as shown:
            self.assertFalse(panel.accept())
        shown.assert_called_once()
        self.assertIn(words, shown.call_args[0][1])
        self.assertTrue(FreeCADGui.Control.activeDialog())
        panel.reject()
        process_events()
        self.doc.recompute()
        self.assertTrue(obj.isValid(), obj.getStatusString())

    def test_view_provider_reopens_with_its_class_and_icon(self):
        import os

        obj = self.make()
        name, proxy_class = obj.Name, type(obj.ViewObject.Proxy)
        self.save_and_reopen(f"{type(self).__name__}.FCStd")
        obj = self.doc.getObject(name)
        self.assertIs(type(obj.ViewObject.Proxy), proxy_class)
        self.assertTrue(os.path.isfile(obj.ViewObject.Proxy.getIcon()))
        self.open_panel(obj).reject()
        process_events()
        self.assertTrue(obj.isValid(), obj.getStatusString())
