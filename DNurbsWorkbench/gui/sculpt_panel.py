# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the D-NURBS surface feature: material, boundary and springs.

One document transaction from open to close (transaction_panel.py): Apply and OK
write the changed properties through FreeCADGui.doCommand and recompute; OK
commits, Cancel restores the feature as it was (or removes a new one).
"""

import FreeCAD
from PySide2 import QtWidgets

from ..features.sculpt import BOUNDARY_CHOICES, linked_geometry
from .number_table import add_table_with_buttons, append_row, read_rows, remove_selected_rows
from .transaction_panel import TransactionPanel

MATERIAL_FIELDS = (
    ("Mass", "Mass density (mu)", True),
    ("Damping", "Damping (gamma)", True),
    ("TensionU", "Tension along u (alpha11)", True),
    ("TensionV", "Tension along v (alpha22)", False),
    ("RigidityUU", "Bending along u (beta11)", True),
    ("RigidityUV", "Twist (beta12)", False),
    ("RigidityVV", "Bending along v (beta22)", False),
)
SIDES = (("BoundaryUMin", "u min", True), ("BoundaryUMax", "u max", True),
         ("BoundaryVMin", "v min", False), ("BoundaryVMax", "v max", False))
SPRING_COLUMNS = ("u", "v", "target x", "target y", "target z", "stiffness")
DEFAULT_STIFFNESS = 100.0


class SculptPanel(TransactionPanel):
    """Edits one DNurbsSculpt feature; FreeCAD shows ``self.form`` in the task view."""

    title = "D-NURBS surface"

    def __init__(self, obj):
        super().__init__(obj)
        geometry, _ = linked_geometry(obj)
        self.is_surface = geometry is None or hasattr(geometry, "NbUPoles")
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._material_box())
        layout.addWidget(self._boundary_box())
        layout.addWidget(self._springs_box())
        self.add_status_and_apply(layout)

    # --- building the form ---------------------------------------------------------
    def _material_box(self):
        box = QtWidgets.QGroupBox("Material")
        form = QtWidgets.QFormLayout(box)
        self.material = {}
        for name, label, for_curves in MATERIAL_FIELDS:
            if not (self.is_surface or for_curves):
                continue
            spin = QtWidgets.QDoubleSpinBox()
            spin.setDecimals(6)
            spin.setRange(-1e9, 1e9)  # the feature names a bad value; the panel does not hide it
            spin.setValue(getattr(self.obj, name))
            spin.setToolTip(self.obj.getDocumentationOfProperty(name))
            form.addRow(label, spin)
            # The spin box rounds to its decimals: only a value the user changed is written.
            self.material[name] = (spin, spin.value())
        return box

    def _boundary_box(self):
        box = QtWidgets.QGroupBox("Boundary")
        form = QtWidgets.QFormLayout(box)
        self.boundary = {}
        for name, label, for_curves in SIDES:
            if not (self.is_surface or for_curves):
                continue
            combo = QtWidgets.QComboBox()
            combo.addItems(BOUNDARY_CHOICES)
            combo.setCurrentText(getattr(self.obj, name))
            form.addRow(label, combo)
            self.boundary[name] = combo
        return box

    def _springs_box(self):
        box = QtWidgets.QGroupBox("Springs")
        layout = QtWidgets.QVBoxLayout(box)
        self.springs = QtWidgets.QTableWidget(0, len(SPRING_COLUMNS))
        self.springs.setHorizontalHeaderLabels(SPRING_COLUMNS)
        self.springs.setColumnHidden(1, not self.is_surface)
        for k in range(len(self.obj.SpringU)):
            target = self.obj.SpringTarget[k]
            v = self.obj.SpringV[k] if self.is_surface else 0.0
            self.add_spring_row(self.obj.SpringU[k], v, (target.x, target.y, target.z),
                                self.obj.SpringStiffness[k])
        add_table_with_buttons(layout, self.springs, self.add_default_spring,
                               self.remove_selected_springs)
        return box

    # --- springs ---------------------------------------------------------------------
    def add_spring_row(self, u, v, target, stiffness):
        append_row(self.springs, (u, v) + tuple(target) + (stiffness,))

    def add_default_spring(self):
        """A spring at the middle of the parameter domain pulling 10 % of the size outwards."""
        shape = self.obj.Shape
        if shape.isNull():
            return
        size = 0.1 * shape.BoundBox.DiagonalLength
        if self.is_surface:
            face = shape.Faces[0]
            u0, u1, v0, v1 = face.ParameterRange
            u, v = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
            point = face.valueAt(u, v) + face.normalAt(u, v) * size
        else:
            edge = shape.Edges[0]
            u, v = 0.5 * (edge.FirstParameter + edge.LastParameter), 0.0
            point = edge.valueAt(u) + FreeCAD.Vector(0, 0, size)
        self.add_spring_row(u, v, (point.x, point.y, point.z), DEFAULT_STIFFNESS)

    def remove_selected_springs(self):
        remove_selected_rows(self.springs)

    def spring_values(self):
        """The table as (u, v, target, stiffness) lists; ValueError names a bad cell."""
        return read_rows(self.springs, SPRING_COLUMNS)

    # --- writing back --------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text) for every property the form changed."""
        values = {name: spin.value() for name, (spin, shown) in self.material.items()
                  if spin.value() != shown}
        values.update({name: combo.currentText() for name, combo in self.boundary.items()})
        rows = self.spring_values()
        values["SpringU"] = [r[0] for r in rows]
        if self.is_surface:
            values["SpringV"] = [r[1] for r in rows]
        values["SpringTarget"] = [FreeCAD.Vector(r[2], r[3], r[4]) for r in rows]
        values["SpringStiffness"] = [r[5] for r in rows]
        assignments = []
        for name, value in values.items():
            if value != getattr(self.obj, name):
                assignments.append(f"obj.{name} = {python_literal(value)}")
        return assignments


def python_literal(value):
    """Source text FreeCADGui.doCommand can run for a property value."""
    if isinstance(value, FreeCAD.Vector):
        return f"App.Vector({value.x!r}, {value.y!r}, {value.z!r})"
    if isinstance(value, list):
        return "[" + ", ".join(python_literal(v) for v in value) + "]"
    return repr(value)
