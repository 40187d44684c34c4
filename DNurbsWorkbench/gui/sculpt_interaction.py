# SPDX-License-Identifier: GPL-3.0-or-later
"""Mouse and keys in the 3D view while sculpting: press, drag, release.

Press the left button on the surface: the picked point is projected onto the
current surface, giving the material point (u, v) a new spring holds (or, when
the press lands on a pinned spring's material point, that spring is held
again). Dragging moves the spring's target in the plane through the picked
point facing the camera. Release lets the spring go, or pins it when Shift is
held or the panel's "pin" toggle is on. Esc leaves the mode like Cancel.

Events reach the scene graph before FreeCAD's navigation while the mode is on
(``setRedirectToSceneGraph``); only the events used here are marked handled,
so the other buttons, the wheel and the navigation cube keep working.
"""

import numpy as np
from pivy import coin

from .sculpt_mesh import intersect_ray, nearest_vertex

#: A press this close (pixels) to a pinned spring's material point holds that spring.
GRAB_RADIUS_PX = 12


class SculptInteraction:
    """Connects the 3D ``view`` to a sculpt ``session`` drawn by ``scene``.

    ``pin_on_release()`` says whether a released spring stays (the panel's toggle);
    ``on_escape()`` is called for Esc; ``on_change()`` after each press, drag or
    release (the mode redraws the springs).
    """

    def __init__(self, view, scene, session, pin_on_release, on_escape, on_change):
        self.view = view
        self.viewer = view.getViewer()
        self.scene = scene
        self.session = session
        self.pin_on_release = pin_on_release
        self.on_escape = on_escape
        self.on_change = on_change
        self.projector = None
        self._was_redirected = self.viewer.isRedirectedToSceneGraph()
        self.viewer.setRedirectToSceneGraph(True)
        self._callbacks = []
        for event_type, handler in ((coin.SoMouseButtonEvent, self._on_button),
                                    (coin.SoLocation2Event, self._on_motion),
                                    (coin.SoKeyboardEvent, self._on_key)):
            type_id = event_type.getClassTypeId()
            self._callbacks.append((type_id, self.view.addEventCallbackPivy(type_id, handler)))

    def close(self):
        """Disconnect from the view (idempotent)."""
        for type_id, callback in self._callbacks:
            self.view.removeEventCallbackPivy(type_id, callback)
        self._callbacks = []
        if self.viewer is not None:
            self.viewer.setRedirectToSceneGraph(self._was_redirected)
            self.viewer = None

    @property
    def dragging(self):
        return self.projector is not None

    # --- Coin callbacks -------------------------------------------------------------
    def _on_button(self, node):
        event = node.getEvent()
        if event.getButton() != coin.SoMouseButtonEvent.BUTTON1:
            return
        if event.getState() == coin.SoButtonEvent.DOWN:
            if self.press(event.getPosition()):
                node.setHandled()
        elif self.dragging:
            self.drag(event.getPosition())
            self.release(pin=event.wasShiftDown() or self.pin_on_release())
            node.setHandled()

    def _on_motion(self, node):
        if self.dragging:
            self.drag(node.getEvent().getPosition())
            node.setHandled()

    def _on_key(self, node):
        event = node.getEvent()
        if (event.getKey() == coin.SoKeyboardEvent.ESCAPE
                and event.getState() == coin.SoButtonEvent.DOWN):
            node.setHandled()
            self.on_escape()

    # --- the gestures (pixel positions, origin bottom left, as Coin's events) ----------
    def press(self, position):
        """Hold the surface at pixel ``position``; False when the press misses it."""
        picked = self.pick(position)
        if picked is None:
            return False
        pinned = self.pinned_near(position)
        if pinned is not None:
            spring = self.session.grab_pinned(pinned)
            anchor = self.session.model.evaluate(spring.u, spring.v)
        else:
            spring = self.session.grab(*self.material_point(picked))
            anchor = np.array(spring.target)
        self.projector = self._plane_projector(anchor)
        self.on_change()
        return True

    def drag(self, position):
        if self.projector is None:
            return
        target = self.projector.project(self._normalized(position))
        self.session.drag(target.getValue())
        self.on_change()

    def release(self, pin):
        self.projector = None
        self.session.release(pin=pin)
        self.on_change()

    def material_point(self, picked):
        """(u, v) of the surface point under the cursor, from the point picked on the
        mesh: where the viewing ray through it meets the exact surface, else (grazing
        rays) the projection of the picked point onto the surface."""
        model = self.session.model
        points, _ = self.session.points_and_normals()
        start = self.session.grid.parameters_of(nearest_vertex(points, picked))
        start = model.project(picked, start=start, iterations=20)
        hit = intersect_ray(model, picked, self.ray_direction(picked), start)
        return start if hit is None else hit

    def ray_direction(self, point):
        """Direction of the viewing ray through the 3D ``point``."""
        volume = self._view_volume()
        if volume.getProjectionType() == coin.SbViewVolume.PERSPECTIVE:
            return np.asarray(point) - np.array(volume.getProjectionPoint().getValue())
        return np.array(volume.getProjectionDirection().getValue())

    def cancel_drag(self):
        """Let a held spring go without pinning it (the mode pauses or ends)."""
        if self.dragging:
            self.release(pin=False)

    # --- Coin geometry ---------------------------------------------------------------
    def _region(self):
        return self.viewer.getSoRenderManager().getViewportRegion()

    def _normalized(self, position):
        size = self._region().getViewportSizePixels()
        origin = self._region().getViewportOriginPixels()
        x, y = position.getValue() if hasattr(position, "getValue") else position
        return coin.SbVec2f((x - origin[0]) / float(size[0]), (y - origin[1]) / float(size[1]))

    def _view_volume(self):
        camera = self.view.getCameraNode()
        return camera.getViewVolume(self._region().getViewportAspectRatio())

    def pick(self, position):
        """The 3D point of the sculpted surface under pixel ``position``, or None."""
        x, y = position.getValue() if hasattr(position, "getValue") else position
        action = coin.SoRayPickAction(self._region())
        action.setPoint(coin.SbVec2s(int(x), int(y)))
        action.setRadius(2)
        action.setPickAll(True)
        action.apply(self.viewer.getSoRenderManager().getSceneGraph())
        for k in range(action.getPickedPointList().getLength()):
            point = action.getPickedPointList()[k]
            if point.getPath().containsNode(self.scene.mesh):
                return np.array(point.getPoint().getValue())
        return None

    def screen_position(self, point):
        """Pixel position (x, y), origin bottom left, of the 3D ``point``."""
        normalized = self._view_volume().projectToScreen(coin.SbVec3f(*[float(c) for c in point]))
        size = self._region().getViewportSizePixels()
        origin = self._region().getViewportOriginPixels()
        x, y, _ = normalized.getValue()
        return origin[0] + x * size[0], origin[1] + y * size[1]

    def pinned_near(self, position):
        """Index of the pinned spring whose material point is drawn nearest ``position``
        within GRAB_RADIUS_PX, or None."""
        x, y = position.getValue() if hasattr(position, "getValue") else position
        best, best_distance = None, GRAB_RADIUS_PX
        for k, spring in enumerate(self.session.springs):
            sx, sy = self.screen_position(self.session.model.evaluate(spring.u, spring.v))
            distance = np.hypot(sx - x, sy - y)
            if distance <= best_distance:
                best, best_distance = k, distance
        return best

    def _plane_projector(self, anchor):
        """Mouse -> the plane through ``anchor`` facing the camera."""
        volume = self._view_volume()
        normal = volume.getProjectionDirection()
        plane = coin.SbPlane(normal, coin.SbVec3f(*[float(c) for c in anchor]))
        projector = coin.SbPlaneProjector(plane)
        projector.setViewVolume(volume)
        projector.setWorkingSpace(coin.SbMatrix.identity())
        return projector
