# SPDX-License-Identifier: GPL-3.0-or-later
"""The Coin nodes the sculpt mode draws: the moving surface and its springs.

The feature's own shape is hidden while sculpting; this light scene stands in
for it. Each frame only the coordinates and normals of a fixed quad mesh change
(one ``setValues`` each), and the springs' segments; Coin then redraws. A
render callback counts the frames actually drawn, which is what the frame rate
shown in the panel measures.
"""

import numpy as np
from pivy import coin

SURFACE_COLOR = (0.45, 0.62, 0.85)
PINNED_COLOR = (0.9, 0.55, 0.1)
ACTIVE_COLOR = (0.85, 0.1, 0.1)


class SculptScene:
    """A separator holding the surface mesh (grid shape (su, sv)) and the springs."""

    def __init__(self, grid_shape):
        su, sv = grid_shape
        self.root = coin.SoSeparator()
        self.root.setName("DNurbsSculptScene")
        self.frames_drawn = 0
        self.on_drawn = None  # called (cheap, must not raise) each time Coin draws the scene
        self._counter = coin.SoCallback()
        self._counter.setCallback(self._on_render)
        self.root.addChild(self._counter)
        self.surface = self._surface_nodes(su, sv)
        self.root.addChild(self.surface)
        self.pinned_springs = _SpringNodes(PINNED_COLOR)
        self.active_spring = _SpringNodes(ACTIVE_COLOR)
        self.root.addChild(self.pinned_springs.root)
        self.root.addChild(self.active_spring.root)

    def _surface_nodes(self, su, sv):
        sep = coin.SoSeparator()
        hints = coin.SoShapeHints()
        # Unknown orientation: both sides are lit, whichever way the normals point.
        hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
        hints.shapeType = coin.SoShapeHints.UNKNOWN_SHAPE_TYPE
        material = coin.SoMaterial()
        material.diffuseColor = SURFACE_COLOR
        material.specularColor = (0.3, 0.3, 0.3)
        material.shininess = 0.4
        self.coordinates = coin.SoCoordinate3()
        self.normals = coin.SoNormal()
        binding = coin.SoNormalBinding()
        binding.value = coin.SoNormalBinding.PER_VERTEX
        self.mesh = coin.SoQuadMesh()
        self.mesh.verticesPerRow = sv      # grid rows are u = const, v runs along a row
        self.mesh.verticesPerColumn = su
        for node in (hints, material, self.coordinates, self.normals, binding, self.mesh):
            sep.addChild(node)
        return sep

    def _on_render(self, _user_data, action):
        if action.isOfType(coin.SoGLRenderAction.getClassTypeId()):
            self.frames_drawn += 1
            if self.on_drawn is not None:
                self.on_drawn()

    def show_surface(self, points, normals):
        """points, normals: (su sv, 3) in grid order."""
        count = points.shape[0]
        self.coordinates.point.setValues(0, count, np.ascontiguousarray(points, dtype=np.float32))
        self.normals.vector.setValues(0, count, np.ascontiguousarray(normals, dtype=np.float32))

    def show_springs(self, pinned, active):
        """pinned: list of (material point (3,), target (3,)); active: one pair or None."""
        self.pinned_springs.show(pinned)
        self.active_spring.show([active] if active is not None else [])


class _SpringNodes:
    """Segments from material points to targets, with a dot at each target."""

    def __init__(self, color):
        self.root = coin.SoSeparator()
        material = coin.SoMaterial()
        material.diffuseColor = color
        material.emissiveColor = color
        style = coin.SoDrawStyle()
        style.lineWidth = 2
        style.pointSize = 7
        self.coordinates = coin.SoCoordinate3()
        self.lines = coin.SoLineSet()
        self.points = coin.SoPointSet()
        self.point_coordinates = coin.SoCoordinate3()
        lines = coin.SoSeparator()
        for node in (self.coordinates, self.lines):
            lines.addChild(node)
        dots = coin.SoSeparator()
        for node in (self.point_coordinates, self.points):
            dots.addChild(node)
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE  # presses go to the surface underneath
        for node in (pick, material, style, lines, dots):
            self.root.addChild(node)
        self.show([])

    def show(self, segments):
        if not segments:
            self.lines.numVertices.setNum(0)
            self.coordinates.point.setNum(0)
            self.point_coordinates.point.setNum(0)
            return
        ends = np.array([[a, b] for a, b in segments], dtype=np.float32).reshape(-1, 3)
        self.coordinates.point.setValues(0, ends.shape[0], ends)
        self.coordinates.point.setNum(ends.shape[0])
        self.lines.numVertices.setValues(0, len(segments), [2] * len(segments))
        self.lines.numVertices.setNum(len(segments))
        targets = np.ascontiguousarray(ends[1::2])
        self.point_coordinates.point.setValues(0, targets.shape[0], targets)
        self.point_coordinates.point.setNum(targets.shape[0])
