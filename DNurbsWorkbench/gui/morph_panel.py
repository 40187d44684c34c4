# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the morph feature: energy, rotation, correspondence and output.

Works inside one document transaction (the creating command's, or its own when it
edits an existing feature): Apply and OK write the changed properties through
FreeCADGui.doCommand (recorded in macros) and recompute; OK commits, Cancel aborts,
which restores the feature (or removes the one the command has just made).
"""

import FreeCADGui
from PySide2 import QtWidgets

from ..features.morph import ENUMERATIONS
from .feature_command import object_source
from .messages import show_error
from .sculpt_panel import python_literal

TITLE = "Morph"
# (property, label, kind, (minimum, maximum, decimals)) per group; kind: number, flag, choice
GROUPS = (
    ("Energy (eq. 15)", (
        ("TensionU", "Tension across (alpha11)", "number", (0.0, 1e9, 4)),
        ("TensionV", "Tension around (alpha22)", "number", (0.0, 1e9, 4)),
        ("RigidityUU", "Rigidity across (beta11)", "number", (0.0, 1e9, 4)),
        ("RigidityUV", "Twist (beta12)", "number", (0.0, 1e9, 4)),
        ("RigidityVV", "Rigidity around (beta22)", "number", (0.0, 1e9, 4)))),
    ("Rotation", (
        ("PreserveRotation", "Rotate instead of shrinking (helical)", "flag", None),
        ("RotationConstraint", "Constraint", "choice", None),
        ("EstimateRotation", "Estimate from the correspondence", "flag", None),
        ("Rotation", "Rotation (degrees)", "number", (-360.0, 360.0, 6)))),
    ("Correspondence", (
        ("Offset", "Offset (fraction of a turn)", "number", (0.0, 0.999999, 6)),
        ("Parametrization", "Parametrization", "choice", None))),
    ("Output", (
        ("Output", "Show", "choice", None),
        ("T", "Blend parameter T", "number", (0.0, 1.0, 4)))),
)


class MorphPanel:
    """Edits one DNurbsMorph feature; FreeCAD shows ``self.form`` in the task view."""

    def __init__(self, obj):
        self.obj = obj
        self.doc = obj.Document
        if not self.doc.HasPendingTransaction:
            self.doc.openTransaction("Edit morph")
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle(TITLE)
        layout = QtWidgets.QVBoxLayout(self.form)
        self.fields = {}
        for title, fields in GROUPS:
            layout.addWidget(self._group(title, fields))
        self.status = QtWidgets.QLabel(obj.Status)
        self.status.setWordWrap(True)
        layout.addWidget(self.status)
        apply_button = QtWidgets.QPushButton("Apply")
        apply_button.clicked.connect(self.apply)
        layout.addWidget(apply_button)

    def _group(self, title, fields):
        box = QtWidgets.QGroupBox(title)
        form = QtWidgets.QFormLayout(box)
        for name, label, kind, limits in fields:
            current = getattr(self.obj, name)
            if kind == "number":
                widget = QtWidgets.QDoubleSpinBox()
                widget.setRange(limits[0], limits[1])
                widget.setDecimals(limits[2])
                widget.setValue(float(current))
            elif kind == "flag":
                widget = QtWidgets.QCheckBox()
                widget.setChecked(bool(current))
            else:
                widget = QtWidgets.QComboBox()
                widget.addItems(ENUMERATIONS[name])
                widget.setCurrentText(current)
            widget.setToolTip(self.obj.getDocumentationOfProperty(name))
            form.addRow(label, widget)
            # A spin box rounds to its decimals: only values the user changed are written.
            self.fields[name] = (widget, kind, self.value(name, widget, kind))
        return box

    def refresh(self):
        """Show the feature's values again (setting T, e.g., also switches Output)."""
        for name, (widget, kind, _) in self.fields.items():
            current = getattr(self.obj, name)
            if kind == "number":
                widget.setValue(float(current))
            elif kind == "flag":
                widget.setChecked(bool(current))
            else:
                widget.setCurrentText(current)
            self.fields[name] = (widget, kind, self.value(name, widget, kind))

    @staticmethod
    def value(name, widget, kind):
        if kind == "number":
            return widget.value()
        if kind == "flag":
            return widget.isChecked()
        return widget.currentText()

    def changed_assignments(self):
        """Python assignments (source text) for every property the form changed."""
        lines = []
        for name, (widget, kind, shown) in self.fields.items():
            value = self.value(name, widget, kind)
            if value != shown:
                lines.append(f"obj.{name} = {python_literal(value)}")
        return lines

    def apply(self):
        """Write the changes and recompute; True when the feature recomputed cleanly."""
        FreeCADGui.doCommand(f"obj = {object_source(self.obj)}")
        for line in self.changed_assignments():
            FreeCADGui.doCommand(line)
        FreeCADGui.doCommand("obj.Document.recompute()")
        self.refresh()
        self.status.setText(self.obj.Status)
        return self.obj.isValid()

    # Closing the edit mode commits a pending transaction, so Cancel aborts first.
    def accept(self):
        if not self.apply():
            show_error(TITLE, self.obj.getStatusString() or self.obj.Status)
            return False
        self.doc.commitTransaction()
        FreeCADGui.ActiveDocument.resetEdit()
        return True

    def reject(self):
        self.doc.abortTransaction()  # also removes a feature the command has just made
        FreeCADGui.ActiveDocument.resetEdit()
        return True

    def getStandardButtons(self):
        return QtWidgets.QDialogButtonBox.Ok | QtWidgets.QDialogButtonBox.Cancel
