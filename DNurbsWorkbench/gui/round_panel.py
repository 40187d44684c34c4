# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the rounding feature: edges picked in the 3D view, radius, continuity,
shape; Preview recomputes.

While the panel is open the base solid is shown so that its edges can be picked:
clicking an edge of the base adds it to the list (clicking it again removes it).
One document transaction from open to close (transaction_panel.py): Preview and
OK write the changed properties through FreeCADGui.doCommand and recompute; OK
commits, Cancel restores the feature as it was (or removes a new one).
"""

from PySide2 import QtWidgets

from ..features.round import CONTINUITIES
from .transaction_panel import BasePanel, BasePicker

TITLE = "Round"


class _EdgePicker(BasePicker):
    """A click on an edge of the base toggles it in the panel."""

    def picked(self, sub_name, point):
        if sub_name.startswith("Edge"):
            self.panel.toggle_edge(sub_name)


class RoundTaskPanel(BasePanel):
    """Edits one DNurbsRound feature; FreeCAD shows ``self.form`` in the task view."""

    title = TITLE
    proxy_class_name = "DNurbsRound"

    def __init__(self, obj):
        super().__init__(obj)
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._edges_box())
        layout.addWidget(self._round_box())
        self.add_status_and_apply(layout, "Preview")
        self.listen(_EdgePicker(self))

    # --- widgets ----------------------------------------------------------------
    def _edges_box(self):
        box = QtWidgets.QGroupBox("Edges (click edges of the base to add or remove them)")
        layout = QtWidgets.QVBoxLayout(box)
        self.edges = QtWidgets.QListWidget()
        self.edges.addItems(list(self.obj.Edges))
        layout.addWidget(self.edges)
        remove = QtWidgets.QPushButton("Remove selected")
        remove.clicked.connect(self.remove_selected_edges)
        layout.addWidget(remove)
        return box

    def _round_box(self):
        box = QtWidgets.QGroupBox("Blend")
        form = QtWidgets.QFormLayout(box)
        self.radius = QtWidgets.QDoubleSpinBox()
        self.radius.setDecimals(4)
        self.radius.setRange(1e-4, 1e6)
        self.radius.setSuffix(" mm")
        self.radius.setValue(float(self.obj.Radius))
        self.radius.setToolTip(self.obj.getDocumentationOfProperty("Radius"))
        form.addRow("Radius", self.radius)
        self.continuity = QtWidgets.QComboBox()
        self.continuity.addItems(CONTINUITIES)
        self.continuity.setCurrentText(self.obj.Continuity)
        self.continuity.setToolTip(self.obj.getDocumentationOfProperty("Continuity"))
        form.addRow("Continuity", self.continuity)
        self.fullness = QtWidgets.QDoubleSpinBox()
        self.fullness.setRange(0.1, 3.0)
        self.fullness.setSingleStep(0.05)
        self.fullness.setValue(float(self.obj.Fullness))
        self.fullness.setToolTip(self.obj.getDocumentationOfProperty("Fullness"))
        form.addRow("Fullness", self.fullness)
        self.setback = QtWidgets.QDoubleSpinBox()
        self.setback.setDecimals(4)
        self.setback.setRange(0.0, 1e6)
        self.setback.setSuffix(" mm")
        self.setback.setValue(float(self.obj.Setback))
        self.setback.setToolTip(self.obj.getDocumentationOfProperty("Setback"))
        form.addRow("Setback", self.setback)
        return box

    # --- edges --------------------------------------------------------------------
    def edge_names(self):
        return [self.edges.item(i).text() for i in range(self.edges.count())]

    def toggle_edge(self, name):
        names = self.edge_names()
        if name in names:
            self.edges.takeItem(names.index(name))
        else:
            self.edges.addItem(name)

    def remove_selected_edges(self):
        for item in self.edges.selectedItems():
            self.edges.takeItem(self.edges.row(item))

    # --- writing back ---------------------------------------------------------------
    def changed_assignments(self):
        """Python assignments (source text) for every property the form changed."""
        values = {"Edges": self.edge_names(), "Radius": self.radius.value(),
                  "Continuity": self.continuity.currentText(),
                  "Fullness": self.fullness.value(), "Setback": self.setback.value()}
        out = []
        for name, value in values.items():
            current = getattr(self.obj, name)
            current = float(current) if name in ("Radius", "Setback") else current
            if name == "Edges":
                current = list(current)
            if value != current:
                out.append(f"obj.{name} = {value!r}")
        return out
