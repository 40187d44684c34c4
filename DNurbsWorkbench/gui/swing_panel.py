# SPDX-License-Identifier: GPL-3.0-or-later
"""Task panel of the swing feature: the sweep's panel with the swing's own settings
(Piegl's alpha; the Axes placement is shown, and edited in the property editor)."""

from PySide2 import QtWidgets

from .sweep_panel import CrossSectionPanel


class SwingTaskPanel(CrossSectionPanel):
    title = "Swing"

    def kind_widgets(self, form):
        self.alpha = QtWidgets.QDoubleSpinBox()
        self.alpha.setDecimals(6)
        self.alpha.setRange(-1e6, 1e6)
        self.alpha.setValue(self.obj.Alpha)
        self.alpha_shown = self.alpha.value()
        self.alpha.setToolTip(self.obj.getDocumentationOfProperty("Alpha"))
        form.addRow("Alpha", self.alpha)
        axes = self.obj.Axes
        form.addRow("Axes", QtWidgets.QLabel("origin (%.4g, %.4g, %.4g), rotation %.4g deg" % (
            axes.Base.x, axes.Base.y, axes.Base.z, axes.Rotation.Angle * 57.29577951308232)))

    def kind_values(self):
        value = self.alpha.value()
        return {"Alpha": value} if value != self.alpha_shown else {}
