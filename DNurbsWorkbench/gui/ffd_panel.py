# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the free-form deformation feature: lattice, held faces, springs,
material; Preview recomputes.

While the panel is open the base is shown: clicking a point of it in the 3D view
adds a spring there (its target starts a fifth of the base's height above; edit
it in the table). One document transaction from open to close
(transaction_panel.py): Preview and OK write the changed properties through
FreeCADGui.doCommand and recompute; OK commits, Cancel restores the feature as
it was (or removes a new one).
"""

import FreeCAD
from PySide2 import QtWidgets

from ..features.ffd import AXES, FACES, RIGIDITIES, TENSIONS
from .sculpt_panel import python_literal
from .number_table import add_table_with_buttons, append_row, read_rows, remove_selected_rows
from .transaction_panel import BasePanel, BasePicker

TITLE = "Free-form deformation"
SPRING_COLUMNS = ("point x", "point y", "point z", "target x", "target y", "target z", "stiffness")
DEFAULT_STIFFNESS = 100.0
MATERIAL = (("Mass", "Mass density (mu)"), ("Damping", "Damping (gamma)")) + tuple(
    (name, "Tension along %s" % axis) for name, axis in zip(TENSIONS, "xyz")) + tuple(
    (name, "Rigidity %s" % pair) for name, pair in zip(RIGIDITIES, ("xx", "xy", "xz", "yy", "yz", "zz")))


class _PointPicker(BasePicker):
    """A click on the base adds a spring at the picked point."""

    def picked(self, sub_name, point):
        if sub_name:
            self.panel.add_spring_at(FreeCAD.Vector(*point))


class FFDTaskPanel(BasePanel):
    """Edits one DNurbsFFD feature; FreeCAD shows ``self.form`` in the task view."""

    title = TITLE
    proxy_class_name = "DNurbsFFD"

    def __init__(self, obj):
        super().__init__(obj)
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._lattice_box())
        layout.addWidget(self._held_box())
        layout.addWidget(self._springs_box())
        layout.addWidget(self._material_box())
        layout.addWidget(self._solver_box())
        self.add_status_and_apply(layout, "Preview")
        self.listen(_PointPicker(self))

    # --- widgets ----------------------------------------------------------------
    def _spin(self, name, integer=False, low=-1e9, high=1e9):
        spin = QtWidgets.QSpinBox() if integer else QtWidgets.QDoubleSpinBox()
        if not integer:
            spin.setDecimals(6)
        spin.setRange(int(low) if integer else low, int(high) if integer else high)
        spin.setValue(plain_number(getattr(self.obj, name)))
        spin.setToolTip(self.obj.getDocumentationOfProperty(name))
        # a spin box rounds to its decimals: only a value the user changed is written
        self.values[name] = (spin, spin.value())
        return spin

    def _lattice_box(self):
        self.values = {}
        box = QtWidgets.QGroupBox("Lattice (control points and degree per direction)")
        grid = QtWidgets.QGridLayout(box)
        for column, axis in enumerate(AXES):
            grid.addWidget(QtWidgets.QLabel(axis.lower()), 0, column + 1)
            grid.addWidget(self._spin("Lattice" + axis, True, 0, 99), 1, column + 1)
            grid.addWidget(self._spin("Degree" + axis, True, 1, 3), 2, column + 1)
        grid.addWidget(QtWidgets.QLabel("Points"), 1, 0)
        grid.addWidget(QtWidgets.QLabel("Degree"), 2, 0)
        return box

    def _held_box(self):
        box = QtWidgets.QGroupBox("Held lattice faces")
        grid = QtWidgets.QGridLayout(box)
        self.held = {}
        for k, face in enumerate(FACES):
            check = QtWidgets.QCheckBox(face)
            check.setChecked(face in self.obj.HeldFaces)
            grid.addWidget(check, k % 2, k // 2)
            self.held[face] = check
        return box

    def _springs_box(self):
        box = QtWidgets.QGroupBox("Springs (click the shape to add one there)")
        layout = QtWidgets.QVBoxLayout(box)
        self.springs = QtWidgets.QTableWidget(0, len(SPRING_COLUMNS))
        self.springs.setHorizontalHeaderLabels(SPRING_COLUMNS)
        for p, t, k in zip(self.obj.SpringPoint, self.obj.SpringTarget, self.obj.SpringStiffness):
            self.add_spring_row(p, t, k)
        add_table_with_buttons(layout, self.springs, self.add_default_spring,
                               self.remove_selected_springs)
        return box

    def _material_box(self):
        box = QtWidgets.QGroupBox("Material")
        form = QtWidgets.QFormLayout(box)
        for name, label in MATERIAL:
            form.addRow(label, self._spin(name))
        return box

    def _solver_box(self):
        box = QtWidgets.QGroupBox("Solver")
        form = QtWidgets.QFormLayout(box)
        form.addRow("Tolerance (mm, 0: automatic)", self._spin("Tolerance"))
        form.addRow("Steps (0: equilibrium)", self._spin("Steps", True, 0, 1000000))
        form.addRow("Time step", self._spin("TimeStep"))
        return box

    # --- springs ------------------------------------------------------------------
    def add_spring_row(self, point, target, stiffness):
        append_row(self.springs, (point.x, point.y, point.z, target.x, target.y, target.z,
                                  stiffness))

    def add_spring_at(self, point):
        """A spring at ``point`` pulling it up by a fifth of the base's height."""
        base = self.obj.Base
        height = base.Shape.BoundBox.ZLength if base is not None else 0.0
        lift = 0.2 * (height if height > 0 else max(base.Shape.BoundBox.DiagonalLength, 1.0))
        self.add_spring_row(point, point + FreeCAD.Vector(0, 0, lift), DEFAULT_STIFFNESS)

    def add_default_spring(self):
        """A spring at the middle of the top of the base's bounding box."""
        if self.obj.Base is None or self.obj.Base.Shape.isNull():
            return
        bb = self.obj.Base.Shape.BoundBox
        self.add_spring_at(FreeCAD.Vector(bb.Center.x, bb.Center.y, bb.ZMax))

    def remove_selected_springs(self):
        remove_selected_rows(self.springs)

    def spring_values(self):
        """The table as rows of 7 floats; ValueError names a bad cell."""
        return read_rows(self.springs, SPRING_COLUMNS)

    # --- writing back ---------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text) for every property the form changed."""
        values = {name: spin.value() for name, (spin, shown) in self.values.items() if spin.value() != shown}
        values["HeldFaces"] = [face for face in FACES if self.held[face].isChecked()]
        rows = self.spring_values()
        values["SpringPoint"] = [FreeCAD.Vector(*r[0:3]) for r in rows]
        values["SpringTarget"] = [FreeCAD.Vector(*r[3:6]) for r in rows]
        values["SpringStiffness"] = [r[6] for r in rows]
        out = []
        for name, value in values.items():
            current = plain_number(getattr(self.obj, name))
            if isinstance(current, (list, tuple)):
                current = list(current)
            if value != current:
                out.append(f"obj.{name} = {python_literal(value)}")
        return out


def plain_number(value):
    """A length (Tolerance) as its number of mm; anything else unchanged."""
    return getattr(value, "Value", value)
