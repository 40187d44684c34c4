# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the surface-fit feature: net, mode, spring constant, and what the fit
achieved.

One document transaction from open to close (transaction_panel.py): Apply and OK
write the changed properties through FreeCADGui.doCommand and recompute; OK
commits, Cancel aborts (which also removes a feature the command has just made).
Apply itself says why a recompute failed.
"""

from PySide2 import QtWidgets

from ..features.fit import MODES
from .transaction_panel import TransactionPanel

TITLE = "Fit surface to points"
INTEGER_FIELDS = (("PolesU", "Poles along u", 2, 200), ("PolesV", "Poles along v", 2, 200),
                  ("DegreeU", "Degree along u", 1, 5), ("DegreeV", "Degree along v", 1, 5))


class FitPanel(TransactionPanel):
    """Edits one DNurbsFit feature; FreeCAD shows ``self.form`` in the task view."""

    title = TITLE
    transaction = "Edit surface fit"
    report_failed_apply = True

    def __init__(self, obj):
        super().__init__(obj)
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._net_box())
        layout.addWidget(self._fit_box())
        self.result = QtWidgets.QLabel()
        self.result.setWordWrap(True)
        layout.addWidget(self.result)
        apply_button = QtWidgets.QPushButton("Apply")
        apply_button.clicked.connect(self.apply)
        layout.addWidget(apply_button)
        self.show_state()

    # --- building the form ---------------------------------------------------------
    def _net_box(self):
        box = QtWidgets.QGroupBox("Net")
        form = QtWidgets.QFormLayout(box)
        self.integers = {}
        for name, label, low, high in INTEGER_FIELDS:
            spin = QtWidgets.QSpinBox()
            spin.setRange(low, high)
            spin.setValue(getattr(self.obj, name))
            spin.setToolTip(self.obj.getDocumentationOfProperty(name))
            form.addRow(label, spin)
            self.integers[name] = spin
        return box

    def _fit_box(self):
        box = QtWidgets.QGroupBox("Fit")
        form = QtWidgets.QFormLayout(box)
        self.mode = QtWidgets.QComboBox()
        self.mode.addItems(MODES)
        self.mode.setCurrentText(self.obj.Mode)
        form.addRow("Mode", self.mode)
        self.c = QtWidgets.QLineEdit(repr(self.obj.SpringConstant))
        self.c.setToolTip(self.obj.getDocumentationOfProperty("SpringConstant"))
        form.addRow("Spring constant c", self.c)
        self.gcv = QtWidgets.QCheckBox("Choose c by cross-validation (GCV)")
        self.gcv.setChecked(self.obj.ChooseByGCV)
        form.addRow(self.gcv)
        self.tension = QtWidgets.QLineEdit(repr(self.obj.Tension))
        self.tension.setToolTip(self.obj.getDocumentationOfProperty("Tension"))
        form.addRow("Tension", self.tension)
        self.mode.currentTextChanged.connect(self._enable)
        self.gcv.toggled.connect(self._enable)
        self._enable()
        return box

    def _enable(self, *_):
        approximate = self.mode.currentText() == "Approximate"
        self.gcv.setEnabled(approximate)
        self.c.setEnabled(approximate and not self.gcv.isChecked())

    def show_state(self):
        o = self.obj
        if o.PointCount:
            text = (f"rms {o.Rms.Value:.4g} mm, max {o.MaxDeviation.Value:.4g} mm, energy {o.Energy:.4g}, "
                    f"c {o.ChosenC:.4g}")
            if o.ChooseByGCV:
                text += f" (effective parameters {o.EffectiveParameters:.1f})"
            self.result.setText(text + "\n" + o.Status)
        else:
            self.result.setText(o.Status)

    # --- writing back --------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text) for every property the form changed."""
        values = {name: spin.value() for name, spin in self.integers.items()}
        values["Mode"] = self.mode.currentText()
        values["ChooseByGCV"] = self.gcv.isChecked()
        for name, field in (("SpringConstant", self.c), ("Tension", self.tension)):
            try:
                values[name] = float(field.text())
            except ValueError:
                raise ValueError(f"{name}: {field.text()!r} is not a number") from None
        return [f"obj.{name} = {value!r}" for name, value in values.items() if value != getattr(self.obj, name)]
