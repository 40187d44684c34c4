# SPDX-License-Identifier: GPL-3.0-or-later
"""A logarithmic slider with its value shown beside it (material densities span decades)."""

import math

from PySide2 import QtCore, QtWidgets

STEPS = 1000  # integer positions of the underlying QSlider


class LogSlider(QtWidgets.QWidget):
    """Values from ``low`` to ``high`` (> 0) on a log scale; with ``zero=True`` the
    leftmost position is exactly 0. ``changed`` calls ``on_change(value)``."""

    def __init__(self, low, high, value, on_change, zero=False, parent=None):
        super().__init__(parent)
        self.low, self.high, self.zero = float(low), float(high), zero
        self.on_change = on_change
        layout = QtWidgets.QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.slider = QtWidgets.QSlider(QtCore.Qt.Horizontal)
        self.slider.setRange(0, STEPS)
        self.label = QtWidgets.QLabel()
        self.label.setMinimumWidth(60)
        self.label.setAlignment(QtCore.Qt.AlignRight | QtCore.Qt.AlignVCenter)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.label)
        self._value = float(value)
        self.slider.setValue(self.position_of(self._value))
        self._show()
        self.slider.valueChanged.connect(self._moved)

    def value(self):
        return self._value

    def setValue(self, value):
        """Set the value (it is kept exactly, the knob goes to the nearest position) and
        report it, as a user's move would."""
        self._value = float(value)
        self.slider.blockSignals(True)
        self.slider.setValue(self.position_of(self._value))
        self.slider.blockSignals(False)
        self._show()
        self.on_change(self._value)

    def position_of(self, value):
        if value <= 0 or (self.zero and value < self.low):
            return 0
        span = math.log(self.high / self.low)
        first = 1 if self.zero else 0
        t = math.log(min(max(value, self.low), self.high) / self.low) / span
        return first + int(round(t * (STEPS - first)))

    def value_at(self, position):
        if self.zero and position == 0:
            return 0.0
        first = 1 if self.zero else 0
        t = (position - first) / float(STEPS - first)
        return self.low * math.exp(t * math.log(self.high / self.low))

    def _moved(self, position):
        self._value = self.value_at(position)
        self._show()
        self.on_change(self._value)

    def _show(self):
        self.label.setText(f"{self._value:.3g}")
