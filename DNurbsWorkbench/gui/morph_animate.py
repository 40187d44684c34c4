# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_MorphAnimate: play a morph, stepping its blend parameter T.

The task panel has a slider over T and a Play/Pause button; playing advances T by
``step`` every ``interval_ms`` (a Qt timer, so FreeCAD stays responsive) and wraps
from 1 back to 0. The feature shows its section while the panel is open. OK keeps the
T shown; Cancel restores the feature's T and Output. Frames are not undo steps.
"""

import FreeCAD
import FreeCADGui
from PySide2 import QtCore, QtWidgets

from .. import paths
from .messages import show_error

SLIDER_STEPS = 200


def selected_morph():
    """The one selected DNurbsMorph feature, or None."""
    selection = FreeCADGui.Selection.getSelection()
    if len(selection) != 1:
        return None
    obj = selection[0]
    return obj if type(getattr(obj, "Proxy", None)).__name__ == "DNurbsMorph" else None


class MorphAnimationPanel:
    """Slider and Play button over ``obj.T``; FreeCAD shows ``self.form``."""

    def __init__(self, obj, step=0.02, interval_ms=40):
        self.obj = obj
        self.step_size = step
        self.saved = (obj.T, obj.Output)
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle("Animate morph")
        layout = QtWidgets.QVBoxLayout(self.form)
        self.label = QtWidgets.QLabel()
        layout.addWidget(self.label)
        self.slider = QtWidgets.QSlider(QtCore.Qt.Horizontal)
        self.slider.setRange(0, SLIDER_STEPS)
        self.slider.setValue(round(obj.T * SLIDER_STEPS))
        self.slider.valueChanged.connect(lambda v: self.show_t(v / SLIDER_STEPS))
        layout.addWidget(self.slider)
        self.play_button = QtWidgets.QPushButton("Play")
        self.play_button.clicked.connect(self.toggle)
        layout.addWidget(self.play_button)
        self.timer = QtCore.QTimer(self.form)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.step)
        self.show_t(obj.T)

    def show_t(self, t):
        """Show the section at t (recomputes the feature only)."""
        self.obj.T = float(t)  # also sets Output = "Section"
        self.obj.recompute()
        self.label.setText(f"T = {self.obj.T:.3f}")
        if self.slider.value() != round(self.obj.T * SLIDER_STEPS):
            self.slider.blockSignals(True)
            self.slider.setValue(round(self.obj.T * SLIDER_STEPS))
            self.slider.blockSignals(False)
        if FreeCAD.GuiUp:
            FreeCADGui.updateGui()

    def step(self):
        """One frame: T + step, wrapping past 1 to 0."""
        t = self.obj.T + self.step_size
        self.show_t(0.0 if t > 1.0 + 1e-12 else min(t, 1.0))

    @property
    def playing(self):
        return self.timer.isActive()

    def toggle(self):
        if self.playing:
            self.timer.stop()
            self.play_button.setText("Play")
        else:
            self.timer.start()
            self.play_button.setText("Pause")

    def accept(self):
        self.timer.stop()
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        self.timer.stop()
        self.obj.T, self.obj.Output = self.saved
        self.obj.recompute()
        FreeCADGui.Control.closeDialog()
        return True

    def getStandardButtons(self):
        return QtWidgets.QDialogButtonBox.Ok | QtWidgets.QDialogButtonBox.Cancel


class CommandDNurbsMorphAnimate:
    """Open the animation panel for the selected morph."""

    def GetResources(self):
        return {"Pixmap": paths.icon_path("DNurbs_MorphAnimate.svg"),
                "MenuText": "Animate morph",
                "ToolTip": "Play the selected morph: a slider and a Play button step its "
                           "blend parameter T and show the intermediate shape"}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        obj = selected_morph()
        if obj is None:
            show_error("Animate morph", "Select one morph feature (made with DNurbs > Morph).")
            return
        if FreeCADGui.Control.activeDialog():
            show_error("Animate morph", "Close the open task panel first.")
            return
        panel = MorphAnimationPanel(obj)
        obj.ViewObject.Proxy.animation = panel  # kept for tests and scripts; never saved
        FreeCADGui.Control.showDialog(panel)
