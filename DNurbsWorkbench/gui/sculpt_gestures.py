# SPDX-License-Identifier: GPL-3.0-or-later
"""Synthetic mouse gestures in a FreeCAD 3D view: press, move and release as Qt events.

The events go to the view's OpenGL viewport exactly as a real mouse's would
(through Quarter's translation into Coin events and FreeCAD's event handling),
so the tests and the frame-rate bench exercise the sculpt mode the way a user
does. Positions are Qt pixels of the viewport, origin top left.
"""

from PySide2 import QtCore, QtGui, QtWidgets


def viewport(view):
    """The widget of a 3D ``view`` (FreeCADGui ActiveView) that receives mouse events."""
    return view.graphicsView().viewport()


def qt_position(view, coin_position):
    """Qt position (logical pixels, origin top left) of a Coin pixel position (device
    pixels, origin bottom left), as Quarter converts them back (x dpr, y flipped)."""
    x, y = coin_position
    region = view.getViewer().getSoRenderManager().getViewportRegion()
    height = region.getViewportSizePixels()[1]
    ratio = viewport(view).devicePixelRatioF()
    return QtCore.QPointF(x / ratio, (height - 1 - y) / ratio)


def _send(view, kind, position, buttons, modifiers):
    button = QtCore.Qt.LeftButton if kind != QtCore.QEvent.MouseMove else QtCore.Qt.NoButton
    event = QtGui.QMouseEvent(kind, position, button, buttons, modifiers)
    QtWidgets.QApplication.sendEvent(viewport(view), event)


def press(view, position, modifiers=QtCore.Qt.NoModifier):
    _send(view, QtCore.QEvent.MouseButtonPress, position, QtCore.Qt.LeftButton, modifiers)


def move(view, position, modifiers=QtCore.Qt.NoModifier):
    """A move with the left button held."""
    _send(view, QtCore.QEvent.MouseMove, position, QtCore.Qt.LeftButton, modifiers)


def release(view, position, modifiers=QtCore.Qt.NoModifier):
    _send(view, QtCore.QEvent.MouseButtonRelease, position, QtCore.Qt.NoButton, modifiers)


def key(view, qt_key):
    """Press and release a key in the viewport (e.g. QtCore.Qt.Key_Escape)."""
    for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
        event = QtGui.QKeyEvent(kind, qt_key, QtCore.Qt.NoModifier)
        QtWidgets.QApplication.sendEvent(viewport(view), event)
