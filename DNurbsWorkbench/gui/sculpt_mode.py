# SPDX-License-Identifier: GPL-3.0-or-later
"""The sculpt mode (DNurbs_Sculpt): pull a D-NURBS surface around with the mouse.

A task panel drives a ``SculptSession`` (the simulation, sculpt_session.py) on a
Qt timer: every frame advances the implicit scheme one step and redraws a light
Coin mesh (sculpt_scene.py) that stands in for the feature's shape; the mouse
is handled by sculpt_interaction.py. The panel's sliders act at once on the
simulation; Pause stops the motion (the timer keeps the frame rate display).

OK writes the session's result into the feature in one transaction (one undo
step): material, weights mode and the pinned springs as its properties, then
recomputes, so that the kept shape is the feature's equilibrium under those
springs, reproducible by any later recompute (see docs/sculpting.md). Cancel,
Esc in the 3D view, or closing the panel otherwise leaves the document as it
was: nothing is written while sculpting.
"""

import concurrent.futures
import time

import FreeCAD
import FreeCADGui
from PySide2 import QtCore, QtWidgets

from ..features._solver import require_solver
from .feature_command import object_source
from .messages import show_error
from .sculpt_clock import FrameClock
from .sculpt_interaction import SculptInteraction
from .sculpt_panel import python_literal
from .sculpt_scene import SculptScene
from .sculpt_session import SculptSession
from .sculpt_slider import LogSlider

TITLE = "Sculpt"
#: The loop runs when a step ends or Coin has drawn; the timer is a safety net.
TIMER_INTERVAL_MS = 15
PAUSED_INTERVAL_MS = 100
FPS_REFRESH_S = 1.0  # each label change redraws the window: not too often
WEIGHT_CHOICES = ("Frozen", "Dynamic")

# (key, label, low, high, leftmost is zero)
SLIDERS = (
    ("mass", "Mass (mu)", 1e-3, 1e3, False),
    ("damping", "Damping (gamma)", 1e-3, 1e3, True),
    ("tension", "Tension (alpha)", 1e-4, 1e3, True),
    ("rigidity", "Rigidity (beta)", 1e-4, 1e3, True),
    ("stiffness", "Spring stiffness", 1e-1, 1e5, False),
    ("dt", "Time step", 1e-3, 1.0, False),
)


class SculptMode:
    """Task panel and frame loop of one sculpt session on the feature ``obj``.

    FreeCAD shows ``self.form``; ``accept``/``reject`` are its OK/Cancel. Raises
    ValueError (with a message for the user) when ``obj`` cannot be sculpted.
    """

    def __init__(self, obj, view=None, weights=None):
        self.obj = obj
        self.in_dialog = False  # set by show(): OK and Cancel then close the task dialog
        self.doc = obj.Document
        self.session = SculptSession(obj, require_solver(), weights=weights)
        self.view = view or FreeCADGui.getDocument(self.doc.Name).ActiveView
        if not hasattr(self.view, "getViewer"):
            raise ValueError("Sculpt: the active view is not a 3D view")
        self.paused = False
        self.finished = False
        self.clock = FrameClock()
        self.timings = {"solver": 0.0, "draw": 0.0}
        self._drawn_at_show = -1
        self._new_state = False
        self.frames_shown = 0  # states shown (each drawn before the next), for benches
        self._last_fps_text = 0.0
        self.executor = concurrent.futures.ThreadPoolExecutor(
            max_workers=1, thread_name_prefix="DNurbsSculpt")
        self.scene = SculptScene(self.session.grid.shape)
        self.view.getSceneGraph().addChild(self.scene.root)
        self.was_visible = obj.ViewObject.Visibility
        obj.ViewObject.Visibility = False
        # FreeCAD's navigation cube costs as much to draw as all the rest with
        # software OpenGL (measured: 15 -> 26 frames/s under Xvfb): off while
        # sculpting unless the panel turns it on.
        self.cube_was_on = self.view.getViewer().isEnabledNaviCube()
        self.view.getViewer().setEnabledNaviCube(False)
        self.form = self._build_form()
        self.interaction = SculptInteraction(self.view, self.scene, self.session,
                                             pin_on_release=self.pin_box.isChecked,
                                             on_escape=self.escape, on_change=self.springs_changed)
        self.show_state()
        self.timer = QtCore.QTimer()
        self.timer.setInterval(TIMER_INTERVAL_MS)
        self.timer.timeout.connect(self.tick)
        self.timer.start()
        # Run the loop as soon as there is something to do, without polling: when
        # Coin has drawn, and when the worker's step ends (a queued signal, since it
        # comes from the worker thread).
        self.wake = QtCore.QTimer()
        self.wake.setSingleShot(True)
        self.wake.setInterval(0)
        self.wake.timeout.connect(self.tick)
        self.wakeup = _Wakeup()
        self.wakeup.ring.connect(self.wake.start, QtCore.Qt.QueuedConnection)
        self.scene.on_drawn = self.wake.start
        # However the panel goes (OK, Cancel, another dialog, the document closed),
        # the timer stops and the view is restored.
        self.form.destroyed.connect(lambda *_: self.finish())
        self.observer = _DocumentWatch(self)
        FreeCAD.addDocumentObserver(self.observer)

    # --- the panel ------------------------------------------------------------------
    def _build_form(self):
        form = QtWidgets.QWidget()
        form.setWindowTitle(TITLE)
        layout = QtWidgets.QVBoxLayout(form)
        hint = QtWidgets.QLabel(
            "Drag the surface with the left mouse button. Release to let go; hold Shift "
            "(or tick Pin) to keep the spring. Press a pinned spring's point to move it.")
        hint.setWordWrap(True)
        layout.addWidget(hint)
        layout.addWidget(self._material_box())
        options = QtWidgets.QFormLayout()
        self.weights_box = QtWidgets.QComboBox()
        self.weights_box.addItems(WEIGHT_CHOICES)
        self.weights_box.setCurrentText(self.session.weights.capitalize())
        self.weights_box.setToolTip("Frozen: the weights stay; Dynamic: they move too "
                                    "(section 5.4 of the paper)")
        self.weights_box.currentTextChanged.connect(
            lambda text: self.session.set_weights(text.lower()))
        options.addRow("Weights", self.weights_box)
        self.pin_box = QtWidgets.QCheckBox("Pin springs on release")
        options.addRow(self.pin_box)
        self.cube_box = QtWidgets.QCheckBox("Navigation cube (slower drawing)")
        self.cube_box.toggled.connect(lambda on: self.view.getViewer().setEnabledNaviCube(on))
        options.addRow(self.cube_box)
        layout.addLayout(options)
        buttons = QtWidgets.QHBoxLayout()
        self.pause_button = QtWidgets.QPushButton("Pause")
        self.pause_button.setCheckable(True)
        self.pause_button.toggled.connect(self.set_paused)
        self.clear_button = QtWidgets.QPushButton("Remove pinned springs")
        self.clear_button.clicked.connect(self.clear_pinned)
        buttons.addWidget(self.pause_button)
        buttons.addWidget(self.clear_button)
        layout.addLayout(buttons)
        self.fps_label = QtWidgets.QLabel("-- frames/s")
        self.status = QtWidgets.QLabel("")
        self.status.setWordWrap(True)
        layout.addWidget(self.fps_label)
        layout.addWidget(self.status)
        return form

    def _material_box(self):
        box = QtWidgets.QGroupBox("Material and springs")
        form = QtWidgets.QFormLayout(box)
        material = self.session.material
        # Tension and rigidity have several components: a slider scales them all,
        # keeping their ratios, and shows the largest.
        self.tension_shape = _shape_of(material["tension"])
        self.rigidity_shape = _shape_of(material["rigidity"])
        start = {"mass": material["mass"], "damping": material["damping"],
                 "tension": max(material["tension"]), "rigidity": max(material["rigidity"]),
                 "stiffness": self.session.stiffness, "dt": self.session.dt}
        self.sliders = {}
        for key, label, low, high, zero in SLIDERS:
            slider = LogSlider(low, high, start[key], lambda value, k=key: self.set_value(k, value),
                               zero=zero)
            form.addRow(label, slider)
            self.sliders[key] = slider
        return box

    def set_value(self, key, value):
        """A slider moved: pass its value to the simulation at once."""
        try:
            if key == "stiffness":
                self.session.set_stiffness(value)
            elif key == "dt":
                self.session.set_dt(value)
            elif key == "tension":
                self.session.set_material(tension=tuple(value * c for c in self.tension_shape))
            elif key == "rigidity":
                self.session.set_material(rigidity=tuple(value * c for c in self.rigidity_shape))
            else:
                self.session.set_material(**{key: value})
        except ValueError as error:  # e.g. both tension and rigidity at 0
            self.status.setText(f"Not applied: {error}")
            return
        self.status.setText("")

    # --- the frame loop -------------------------------------------------------------
    # A frame: show the state of the last step, and start the next step in the
    # worker thread at once, so that it runs while Coin draws this one. The next
    # frame comes when both the step and the drawing are done.
    def tick(self):
        if self.finished or not self.session.step_done():
            return
        if self.session.stepping:
            try:
                self.session.finish_step()
            except (RuntimeError, ValueError) as error:  # diverged, or a bad state
                self.pause_button.setChecked(True)
                self.status.setText(f"Paused: {error}")
                return
            self.timings["solver"] = self.session.last_step["seconds"]
            self._new_state = True
        if self.scene.frames_drawn == self._drawn_at_show:
            return  # the last state shown has not been drawn yet
        if not self.paused:  # first, so that the mesh below is built while it runs
            self.session.start_step(self.executor, self.wakeup.ring.emit)
        if self._new_state:
            started = time.perf_counter()
            self.show_state()  # from the snapshot of the step just finished
            self.timings["draw"] = time.perf_counter() - started
            self._new_state = False
            self._drawn_at_show = self.scene.frames_drawn
            self.frames_shown += 1
            self.clock.tick()
        now = time.perf_counter()
        if now - self._last_fps_text >= FPS_REFRESH_S and not self.paused:
            self._last_fps_text = now
            self.fps_label.setText(self.fps_text())

    def show_state(self):
        points, normals = self.session.points_and_normals()
        self.scene.show_surface(points, normals)
        self.show_springs()

    def springs_changed(self):
        """A press, drag or release: the next frame shows it. (Redrawing at once, for
        every mouse move, would cost a frame each; paused, there is no next frame.)"""
        if self.paused or self.finished:
            self.show_springs()

    def show_springs(self):
        model = self.session.model
        pairs = [(model.evaluate(s.u, s.v), s.target) for s in self.session.springs]
        active = self.session.active
        self.scene.show_springs(pairs, None if active is None else
                                (model.evaluate(active.u, active.v), active.target))

    def fps(self):
        return self.clock.fps()

    def fps_text(self):
        return (f"{self.clock.fps():.0f} frames/s (solver {1e3 * self.timings['solver']:.0f} ms, "
                f"mesh {1e3 * self.timings['draw']:.1f} ms)")

    def set_paused(self, paused):
        self.paused = bool(paused)
        self.pause_button.setText("Resume" if self.paused else "Pause")
        # Paused, nothing is redrawn: poll slowly, and step at once on resume.
        self.timer.setInterval(PAUSED_INTERVAL_MS if self.paused else TIMER_INTERVAL_MS)
        self._drawn_at_show = -1
        self.clock.reset()
        if self.paused:
            self.fps_label.setText("paused")

    def clear_pinned(self):
        self.session.clear_pinned()
        self.show_springs()

    # --- leaving ----------------------------------------------------------------------
    def finish(self):
        """Stop the timer, give the view back, show the feature again (idempotent)."""
        if self.finished:
            return
        self.finished = True
        self.timer.stop()
        self.wake.stop()
        self.scene.on_drawn = None
        self.session.wait()
        self.executor.shutdown(wait=True)
        FreeCAD.removeDocumentObserver(self.observer)
        if self.observer.document_gone:
            return  # the view and the feature are gone with it
        self.interaction.close()
        self.view.getSceneGraph().removeChild(self.scene.root)
        self.view.getViewer().setEnabledNaviCube(self.cube_was_on)
        if not self.observer.feature_gone:
            self.obj.ViewObject.Visibility = self.was_visible

    def changed_properties(self):
        """{name: value} of the feature's properties the session changes."""
        values = self.session.assignments()
        values["SpringTarget"] = [FreeCAD.Vector(*t) for t in values["SpringTarget"]]
        return {name: value for name, value in values.items()
                if value != getattr(self.obj, name)}

    def keep(self):
        """Write the result in one transaction and recompute; True when the feature is
        valid afterwards (otherwise the transaction is undone and the reason shown)."""
        self.interaction.cancel_drag()
        changed = self.changed_properties()
        if not changed:
            return True
        self.doc.openTransaction(TITLE)
        FreeCADGui.doCommand(f"obj = {object_source(self.obj)}")
        for name, value in changed.items():
            FreeCADGui.doCommand(f"obj.{name} = {python_literal(value)}")
        FreeCADGui.doCommand("obj.Document.recompute()")
        if self.obj.isValid():
            self.doc.commitTransaction()
            return True
        reason = self.obj.getStatusString() or self.obj.Status
        self.doc.abortTransaction()
        self.doc.recompute()  # back to the valid shape of the restored properties
        show_error(TITLE, f"{reason}\nThe sculpt session stays open.")
        return False

    def show(self):
        """Open the task panel (the mode runs from construction until it closes)."""
        FreeCADGui.Control.showDialog(self)
        self.in_dialog = True

    def accept(self):
        if not self.finished and not self.keep():
            return False
        self.finish()
        self._close_dialog()
        return True

    def reject(self):
        self.finish()
        self._close_dialog()
        return True

    def _close_dialog(self):
        # Also when called by FreeCAD's own OK/Cancel: 0.20 defers the deletion.
        if self.in_dialog and FreeCADGui.Control.activeDialog():
            self.in_dialog = False
            FreeCADGui.Control.closeDialog()

    def escape(self):
        """Esc in the 3D view: Cancel, after the Coin event has been handled."""
        QtCore.QTimer.singleShot(0, self.reject)

    def getStandardButtons(self):
        return QtWidgets.QDialogButtonBox.Ok | QtWidgets.QDialogButtonBox.Cancel


class _DocumentWatch:
    """Ends the mode (as Cancel) when its feature or its document is deleted."""

    def __init__(self, mode):
        self.mode = mode
        self.document = mode.doc.Name
        self.feature = mode.obj.Name
        self.document_gone = False
        self.feature_gone = False

    def slotDeletedObject(self, obj):
        if obj.Name == self.feature and obj.Document.Name == self.document:
            self.feature_gone = True
            self._end()

    def slotDeletedDocument(self, doc):
        if doc.Name == self.document:
            self.document_gone = self.feature_gone = True
            self._end()

    def _end(self):
        if not self.mode.finished:
            self.mode.finish()
            QtCore.QTimer.singleShot(0, self.mode.reject)  # closes the task dialog


class _Wakeup(QtCore.QObject):
    """A signal the worker thread emits when its step ends."""

    ring = QtCore.Signal()


def _shape_of(components):
    """Components divided by the largest (all ones when every component is zero)."""
    top = max(components)
    return tuple(c / top for c in components) if top > 0 else tuple(1.0 for _ in components)
