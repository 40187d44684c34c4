# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the sweep feature (and, subclassed in swing_panel, of the swing):
output, material, constraints on the generators, springs.

One document transaction from open to close (transaction_panel.py): Apply and OK
write the changed properties through FreeCADGui.doCommand and recompute; OK
commits, Cancel restores the feature as it was (or removes a new one).
"""

import FreeCAD
from PySide2 import QtWidgets

from ..features.sweep import FRAMES
from .sculpt_panel import python_literal
from .number_table import add_table_with_buttons, append_row, read_rows, remove_selected_rows
from .transaction_panel import TransactionPanel

ROLES = ("Profile", "Trajectory")
SPRING_COLUMNS = ("on", "u", "v", "target x", "target y", "target z", "stiffness")
SPRING_OWNERS = ("surface", "profile", "trajectory")
DEFAULT_STIFFNESS = 10.0


class CrossSectionPanel(TransactionPanel):
    """Edits a DNurbsSweep or DNurbsSwing; FreeCAD shows ``self.form`` in the task view."""

    title = "Sweep"

    def __init__(self, obj):
        super().__init__(obj)
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._generators_box())
        layout.addWidget(self._material_box())
        layout.addWidget(self._constraints_box())
        layout.addWidget(self._springs_box())
        self.add_status_and_apply(layout)

    # --- building the form ---------------------------------------------------------
    def _generators_box(self):
        box = QtWidgets.QGroupBox("Generators")
        form = QtWidgets.QFormLayout(box)
        for role in ROLES:
            links = getattr(self.obj, role) or []
            text = ", ".join("%s %s" % (o.Label, ",".join(s for s in subs if s)) for o, subs in links)
            form.addRow(role, QtWidgets.QLabel(text or "(none)"))
        self.kind_widgets(form)
        self.solid = QtWidgets.QCheckBox("Closed solid (caps where needed)")
        self.solid.setChecked(bool(self.obj.Solid))
        form.addRow(self.solid)
        self.rest = QtWidgets.QComboBox()
        self.rest.addItems(["Drawn", "None"])
        self.rest.setCurrentText(self.obj.Rest)
        self.rest.setToolTip(self.obj.getDocumentationOfProperty("Rest"))
        form.addRow("Rest shape", self.rest)
        return box

    def kind_widgets(self, form):
        """The sweep's own settings (the swing panel overrides this)."""
        self.frame = QtWidgets.QComboBox()
        self.frame.addItems(list(FRAMES))
        self.frame.setCurrentText(self.obj.Frame)
        self.frame.setToolTip(self.obj.getDocumentationOfProperty("Frame"))
        form.addRow("Frame", self.frame)

    def kind_values(self):
        return {"Frame": self.frame.currentText()}

    def _material_box(self):
        box = QtWidgets.QGroupBox("Material (eq. 15)")
        form = QtWidgets.QFormLayout(box)
        self.material = {}
        for role in ROLES:
            for quantity in ("Tension", "Rigidity"):
                name = role + quantity
                spin = QtWidgets.QDoubleSpinBox()
                spin.setDecimals(6)
                spin.setRange(-1e9, 1e9)  # the feature names a bad value; the panel does not hide it
                spin.setValue(getattr(self.obj, name))
                spin.setToolTip(self.obj.getDocumentationOfProperty(name))
                form.addRow("%s %s" % (role.lower(), quantity.lower()), spin)
                self.material[name] = (spin, spin.value())  # only changed values are written
        return box

    def _constraints_box(self):
        box = QtWidgets.QGroupBox("Held on the generators (comma-separated)")
        form = QtWidgets.QFormLayout(box)
        self.constraints = {}
        for role in ROLES:
            for suffix, label in (("Fixed", "fixed control points"), ("HeldU", "points held at u"),
                                  ("TangentU", "tangents held at u")):
                name = role + suffix
                edit = QtWidgets.QLineEdit(", ".join(repr(x) for x in getattr(self.obj, name)))
                edit.setToolTip(self.obj.getDocumentationOfProperty(name))
                form.addRow("%s %s" % (role.lower(), label), edit)
                self.constraints[name] = edit
        return box

    def _springs_box(self):
        box = QtWidgets.QGroupBox("Springs (u along the profile, v along the trajectory, in [0, 1])")
        layout = QtWidgets.QVBoxLayout(box)
        self.springs = QtWidgets.QTableWidget(0, len(SPRING_COLUMNS))
        self.springs.setHorizontalHeaderLabels(SPRING_COLUMNS)
        obj = self.obj
        for k in range(len(obj.SpringU)):
            self.add_spring_row("surface", obj.SpringU[k], obj.SpringV[k], obj.SpringTarget[k],
                                obj.SpringStiffness[k])
        for role in ROLES:
            us, targets, ks = (getattr(obj, role + "Spring" + s) for s in ("U", "Target", "Stiffness"))
            for u, target, k in zip(us, targets, ks):
                self.add_spring_row(role.lower(), u, 0.0, target, k)
        add_table_with_buttons(layout, self.springs, self.add_default_spring,
                               self.remove_selected_springs, "Add surface spring")
        return box

    # --- springs ---------------------------------------------------------------------
    def add_spring_row(self, owner, u, v, target, stiffness):
        row = append_row(self.springs, (u, v, target[0], target[1], target[2], stiffness), start=1)
        combo = QtWidgets.QComboBox()
        combo.addItems(SPRING_OWNERS)
        combo.setCurrentText(owner)
        self.springs.setCellWidget(row, 0, combo)

    def add_default_spring(self):
        """A surface spring at (0.5, 0.5) pulling 10 % of the size out along the normal."""
        shape = self.obj.Shape
        if shape.isNull():
            return
        face = max(shape.Faces, key=lambda f: f.Area)
        u0, u1, v0, v1 = face.ParameterRange
        uu, vv = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
        point = face.valueAt(uu, vv) + face.normalAt(uu, vv) * (0.1 * shape.BoundBox.DiagonalLength)
        self.add_spring_row("surface", 0.5, 0.5, (point.x, point.y, point.z), DEFAULT_STIFFNESS)

    def remove_selected_springs(self):
        remove_selected_rows(self.springs)

    def spring_rows(self):
        """[(owner, u, v, target, stiffness)] from the table; ValueError names a bad cell."""
        rows = []
        for row, values in enumerate(read_rows(self.springs, SPRING_COLUMNS, start=1)):
            owner = self.springs.cellWidget(row, 0).currentText()
            rows.append((owner, values[0], values[1], FreeCAD.Vector(*values[2:5]), values[5]))
        return rows

    # --- writing back ------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text) of every property the form changed."""
        values = {name: spin.value() for name, (spin, shown) in self.material.items()
                  if spin.value() != shown}
        values.update(self.kind_values())
        values["Solid"] = self.solid.isChecked()
        values["Rest"] = self.rest.currentText()
        for name, edit in self.constraints.items():
            values[name] = _number_list(edit.text(), int if name.endswith("Fixed") else float, name)
        rows = self.spring_rows()
        surface = [r for r in rows if r[0] == "surface"]
        values.update(SpringU=[r[1] for r in surface], SpringV=[r[2] for r in surface],
                      SpringTarget=[r[3] for r in surface], SpringStiffness=[r[4] for r in surface])
        for role in ROLES:
            own = [r for r in rows if r[0] == role.lower()]
            values.update({role + "SpringU": [r[1] for r in own],
                           role + "SpringTarget": [r[3] for r in own],
                           role + "SpringStiffness": [r[4] for r in own]})
        return ["obj.%s = %s" % (name, python_literal(value)) for name, value in values.items()
                if value != getattr(self.obj, name)]


class SweepTaskPanel(CrossSectionPanel):
    title = "Sweep"


def _number_list(text, kind, name):
    parts = [p.strip() for p in text.replace(";", ",").split(",") if p.strip()]
    try:
        return [kind(p) for p in parts]
    except ValueError:
        raise ValueError("%s: %r is not a list of %s" % (
            name, text, "integers" if kind is int else "numbers")) from None

