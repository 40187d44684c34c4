# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the morph feature: energy, rotation, correspondence and output.

One document transaction from open to close (transaction_panel.py): Apply and OK
write the changed properties through FreeCADGui.doCommand and recompute; OK
commits, Cancel restores the feature (or removes the one the command has just made).
"""

from PySide2 import QtWidgets

from ..features.morph import ENUMERATIONS
from .sculpt_panel import python_literal
from .transaction_panel import TransactionPanel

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


class MorphPanel(TransactionPanel):
    """Edits one DNurbsMorph feature; FreeCAD shows ``self.form`` in the task view."""

    title = TITLE
    transaction = "Edit morph"

    def __init__(self, obj):
        super().__init__(obj)
        layout = QtWidgets.QVBoxLayout(self.form)
        self.fields = {}
        for title, fields in GROUPS:
            layout.addWidget(self._group(title, fields))
        self.add_status_and_apply(layout)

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

    def show_state(self):
        self.refresh()
        self.status.setText(self.obj.Status)
