# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the trimmed patch feature: the trim (loops, boundary, quadrature),
then the sculpt panel's material and springs.

It is the D-NURBS surface panel (gui/sculpt_panel.py: one document transaction,
Apply/OK write the changed properties through FreeCADGui.doCommand, Cancel
restores) with the boundary box replaced by the trim box.
"""

from PySide2 import QtWidgets

from ..features.trimmed_patch import HOLDS, LEAF_RULES, MAPPINGS
from .sculpt_panel import SculptPanel


class TrimmedPatchPanel(SculptPanel):
    """Edits one DNurbsTrimmedPatch feature; FreeCAD shows ``self.form``."""

    title = "Trimmed D-NURBS patch"

    # --- the trim box (in place of the sculpt panel's boundary box) ------------------
    def _boundary_box(self):
        box = QtWidgets.QGroupBox("Trim")
        form = QtWidgets.QFormLayout(box)
        self.loops_label = QtWidgets.QLabel(loops_description(self.obj))
        self.loops_label.setWordWrap(True)
        form.addRow("Loops", self.loops_label)
        self.boundary = {}
        for name, label, choices in (("LoopMapping", "Sketch mapping", MAPPINGS),
                                     ("HoldLoops", "Hold along", HOLDS),
                                     ("LeafRule", "Cut cells", LEAF_RULES)):
            combo = QtWidgets.QComboBox()
            combo.addItems(choices)
            combo.setCurrentText(getattr(self.obj, name))
            combo.setToolTip(self.obj.getDocumentationOfProperty(name))
            form.addRow(label, combo)
            self.boundary[name] = combo
        self.boundary["LoopMapping"].setEnabled(bool(self.obj.Loops))
        self.depth = QtWidgets.QSpinBox()
        self.depth.setRange(0, 8)
        self.depth.setValue(self.obj.QuadratureDepth)
        self.depth.setToolTip(self.obj.getDocumentationOfProperty("QuadratureDepth"))
        form.addRow("Subdivision depth", self.depth)
        self.numbers = {}
        for name, label in (("Ghost", "Ghost density"), ("LoopTolerance", "Loop tolerance")):
            edit = QtWidgets.QLineEdit(repr(getattr(self.obj, name)))
            edit.setToolTip(self.obj.getDocumentationOfProperty(name))
            form.addRow(label, edit)
            self.numbers[name] = edit
        self.fixed = QtWidgets.QLineEdit(", ".join(str(i) for i in self.obj.FixedControlPoints))
        self.fixed.setToolTip(self.obj.getDocumentationOfProperty("FixedControlPoints"))
        form.addRow("Fixed control points", self.fixed)
        return box

    def changed_assignments(self):
        assignments = super().changed_assignments()
        values = {"QuadratureDepth": self.depth.value()}
        for name, edit in self.numbers.items():
            values[name] = _number(edit.text(), name)
        values["FixedControlPoints"] = _indices(self.fixed.text())
        for name, value in values.items():
            if value != getattr(self.obj, name):
                assignments.append(f"obj.{name} = {value!r}")
        return assignments

    # --- springs: the default one where there is material ----------------------------
    def add_default_spring(self):
        """A spring at a point of the trimmed face near its middle, pulling 10 % of the
        size along the normal."""
        shape = self.obj.Shape
        if shape.isNull():
            return
        face = shape.Faces[0]
        u0, u1, v0, v1 = face.Surface.bounds()
        grid = [(u0 + (u1 - u0) * i / 20.0, v0 + (v1 - v0) * j / 20.0)
                for i in range(1, 20) for j in range(1, 20)]
        inside = [(u, v) for u, v in grid if face.isPartOfDomain(u, v)]
        if not inside:
            return
        mu = sum(u for u, _ in inside) / len(inside)
        mv = sum(v for _, v in inside) / len(inside)
        u, v = min(inside, key=lambda q: (q[0] - mu) ** 2 + (q[1] - mv) ** 2)
        point = face.valueAt(u, v) + face.normalAt(u, v) * (0.1 * shape.BoundBox.DiagonalLength)
        self.add_spring_row(u, v, (point.x, point.y, point.z), 100.0)


def loops_description(obj):
    if obj.Loops:
        return "sketches: " + ", ".join(s.Label for s in obj.Loops)
    if obj.LoopData:
        return "curves given to makeTrimmedPatch"
    return "the face's own"


def _number(text, name):
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{name}: {text!r} is not a number") from None


def _indices(text):
    items = [t for t in text.replace(";", ",").split(",") if t.strip()]
    try:
        return [int(t) for t in items]
    except ValueError:
        raise ValueError(f"Fixed control points: {text!r} is not a list of integers") from None

