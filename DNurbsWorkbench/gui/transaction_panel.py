# SPDX-License-Identifier: GPL-3.0-or-later
"""Base of the feature task panels: one document transaction from open to close.

A panel edits one feature inside one transaction: the creating command's (see
feature_command.py), or its own, opened here when it edits an existing feature.
Apply (or Preview) writes the properties the form changed through
FreeCADGui.doCommand, so the Python console and macros record them, and
recomputes. OK commits the transaction (one undo step) when the feature
recomputes cleanly and otherwise keeps the panel open with the reason; Cancel
aborts it, which restores the feature as it was or removes the feature the
command has just created.

Closing the edit mode commits a pending transaction, which is why Cancel aborts
before it resets the edit mode.
"""

import FreeCADGui
from PySide2 import QtWidgets

from .feature_command import object_source
from .messages import show_error


class TransactionPanel:
    """Subclass, set ``title``, build the widgets on ``self.form`` and implement
    ``changed_assignments``; override ``show_state`` to refresh after a recompute."""

    title = ""
    #: Undo menu text when the panel opens its own transaction; "" means "Edit <title>".
    transaction = ""
    #: True: Apply itself shows why a recompute failed (OK then does not show it again).
    report_failed_apply = False

    def __init__(self, obj):
        self.obj = obj
        self.doc = obj.Document
        if not self.doc.HasPendingTransaction:
            self.doc.openTransaction(self.transaction or "Edit " + self.title)
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle(self.title)

    def add_status_and_apply(self, layout, button_text="Apply"):
        """The status line and the Apply (Preview) button at the end of ``layout``."""
        self.status = QtWidgets.QLabel(self.obj.Status)
        self.status.setWordWrap(True)
        layout.addWidget(self.status)
        button = QtWidgets.QPushButton(button_text)
        button.clicked.connect(self.apply)
        layout.addWidget(button)

    # --- writing back --------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text, ``obj.Name = value``) for every property the
        form changed; ValueError names a form value that cannot be read."""
        raise NotImplementedError

    def show_state(self):
        """Show the feature's state after a recompute (the status line by default)."""
        self.status.setText(self.obj.Status)

    def failure_text(self):
        return self.obj.getStatusString() or self.obj.Status

    def apply(self):
        """Write the changes and recompute. True when the feature recomputed cleanly,
        False when it did not, None when the form holds a value that cannot be read
        (already reported)."""
        try:
            assignments = self.changed_assignments()
        except ValueError as error:
            show_error(self.title, str(error))
            return None
        FreeCADGui.doCommand(f"obj = {object_source(self.obj)}")
        for line in assignments:
            FreeCADGui.doCommand(line)
        FreeCADGui.doCommand("obj.Document.recompute()")
        self.show_state()
        valid = self.obj.isValid()
        if not valid and self.report_failed_apply:
            show_error(self.title, self.failure_text())
        return valid

    # --- closing -----------------------------------------------------------------------
    def accept(self):
        applied = self.apply()
        if not applied:
            if applied is False and not self.report_failed_apply:
                show_error(self.title, self.failure_text())
            return False
        self.doc.commitTransaction()
        self.closing(accepted=True)
        FreeCADGui.ActiveDocument.resetEdit()
        return True

    def reject(self):
        self.before_abort()
        self.doc.abortTransaction()  # also removes a feature the command has just made
        self.closing(accepted=False)
        FreeCADGui.ActiveDocument.resetEdit()
        return True

    def before_abort(self):
        """Called by Cancel while the feature still exists (the abort may remove it)."""

    def closing(self, accepted):
        """Called by OK after the commit and by Cancel after the abort."""

    def getStandardButtons(self):
        return QtWidgets.QDialogButtonBox.Ok | QtWidgets.QDialogButtonBox.Cancel


class BasePicker:
    """Selection observer of a BasePanel: ``picked(sub_name, point)`` is called for a
    click on the panel's Base (nothing else), while the feature exists."""

    def __init__(self, panel):
        self.panel = panel

    def addSelection(self, doc_name, obj_name, sub_name, point):
        try:
            base = self.panel.obj.Base
        except ReferenceError:              # the feature is gone (undo, closed document)
            self.panel.cleanup()
            return
        if base is not None and obj_name == base.Name:
            self.picked(sub_name, point)

    def picked(self, sub_name, point):
        raise NotImplementedError


class BasePanel(TransactionPanel):
    """A panel that shows its feature's ``Base`` while it is open, so that the user
    can pick on it, and listens to the selection through ``picker``.

    Subclasses set ``proxy_class_name`` (the feature's proxy class) and
    ``self.picker`` (a selection observer, installed with ``listen``)."""

    proxy_class_name = ""

    def __init__(self, obj):
        super().__init__(obj)
        self.picker = None
        self._hidden_base = None

    def listen(self, picker):
        self.show_base(True)
        self.picker = picker
        FreeCADGui.Selection.addObserver(picker)

    def show_base(self, visible):
        base = self.obj.Base
        if base is not None and getattr(base, "ViewObject", None) is not None:
            base.ViewObject.Visibility = visible

    def cleanup(self):
        """Stop listening to the selection (idempotent; also when FreeCAD closes the panel)."""
        if self.picker is not None:
            FreeCADGui.Selection.removeObserver(self.picker)
            self.picker = None

    def before_abort(self):
        self.cleanup()
        self._hidden_base = self.obj.Base

    def closing(self, accepted):
        if accepted:
            self.cleanup()
            self.show_base(False)
            return
        base = self._hidden_base
        if base is not None and getattr(base, "ViewObject", None) is not None:
            # Shown again unless another feature of this kind still uses it.
            base.ViewObject.Visibility = not any(
                getattr(o, "Base", None) is base for o in self.doc.Objects
                if type(getattr(o, "Proxy", None)).__name__ == self.proxy_class_name)
