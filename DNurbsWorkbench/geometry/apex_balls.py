# SPDX-License-Identifier: GPL-3.0-or-later
"""Which corner balls round a vertex where four or more faces meet (an apex).

Rounding every edge at a vertex with a rolling ball of radius r leaves the union
of the balls that fit in the material (outside it, for concave edges).  Their
centres fill the solid shrunk by r: near the vertex, the region bounded by the
faces' offset surfaces S_i - side r n_i.  Where three faces meet those offsets
meet in one point (the corner ball, corner_ball.py); where n >= 4 faces meet
they do not in general: near the vertex the shrunk solid has n - 2 corners, each
where three offsets meet, joined by n - 3 new edges where the offsets of two
faces that share only the vertex cross.  Read on the cycle of faces round the
vertex, the corners are the triangles of a triangulation of the n-gon and the
new edges its diagonals.

The right triangulation is the one whose balls all fit: each ball touches its
three faces and lies on the material's side of every other face's surface at
a distance of at least r.  It is found by dynamic programming over the chords
of the n-gon (the triangulation whose worst ball reaches least past a face,
O(n^3) balls tried); where several fit (a regular pyramid: all balls are one)
the first found is kept and its diagonals have no length.
"""

from dataclasses import dataclass

import numpy as np

from .corner_ball import corner_ball

# mm, relative to max(1, r): how far a ball may reach past a face's surface
FIT_TOL = 1e-9


@dataclass
class ApexCorner:
    """One triangle (i, j, k) of the face cycle (indices in cycle order) and its ball."""
    faces: tuple
    ball: object


def best_triangulation(n, cost):
    """(triangles, worst cost): the triangulation of the polygon 0 .. n-1 whose largest
    ``cost(triangle)`` is least; triangles (i, j, k) with i < j < k."""
    best = {}
    for width in range(2, n):
        for i in range(n - width):
            j = i + width
            options = []
            for k in range(i + 1, j):
                left, right = best.get((i, k), ((), 0.0)), best.get((k, j), ((), 0.0))
                worst = max(cost((i, k, j)), left[1], right[1])
                options.append((worst, left[0] + ((i, k, j),) + right[0]))
            worst, triangles = min(options, key=lambda o: o[0])
            best[(i, j)] = (triangles, worst)
    return best[(0, n - 1)]


def _reach_past(ball, surface, radius, side):
    """How far (mm) the ball reaches past ``surface`` (OrientedSurface), 0 if it fits."""
    u, v = surface.parameter(ball.centre)
    foot = surface.value(u, v)
    depth = -side * float((ball.centre - foot).dot(surface.normal(u, v)))
    return max(0.0, radius - depth)


class ApexBalls:
    """The balls of radius ``radius`` touching three faces of the cycle ``surfaces``.

    surfaces : OrientedSurface of each face, in cycle order round the vertex.
    guesses : (u, v) per face to start Newton's method from (near the vertex).
    """

    def __init__(self, surfaces, radius, side, guesses):
        self.surfaces, self.radius, self.side = surfaces, float(radius), float(side)
        self.guesses = guesses
        self._balls = {}

    def ball(self, triple):
        """CornerBall touching the faces ``triple``; ArithmeticError if none."""
        if triple not in self._balls:
            try:
                self._balls[triple] = corner_ball([self.surfaces[k] for k in triple],
                                                  self.radius, self.side,
                                                  [self.guesses[k] for k in triple])
            except ArithmeticError as exc:
                self._balls[triple] = exc
        found = self._balls[triple]
        if isinstance(found, Exception):
            raise found
        return found

    def misfit(self, triple):
        """How far (mm) the ball of ``triple`` reaches past the other faces (inf: no ball)."""
        try:
            ball = self.ball(triple)
        except ArithmeticError:
            return np.inf
        others = [k for k in range(len(self.surfaces)) if k not in triple]
        return max([_reach_past(ball, self.surfaces[k], self.radius, self.side)
                    for k in others] or [0.0])

    def arrangement(self):
        """[ApexCorner] of the triangulation whose balls all fit; ArithmeticError when
        none does (the smallest misfit is in the message)."""
        n = len(self.surfaces)
        triangles, misfit = best_triangulation(n, self.misfit)
        if misfit > FIT_TOL * max(1.0, self.radius):
            raise ArithmeticError("no arrangement of balls touching three faces each fits "
                                  "between the %d faces (the best reaches %.2g mm past a face)"
                                  % (n, misfit))
        return [ApexCorner(t, self.ball(t)) for t in triangles]


def diagonals(corners, n):
    """{(i, j): [corner index, corner index]} for the diagonals of the triangulation:
    pairs of faces not adjacent in the cycle, shared by two triangles."""
    out = {}
    for c, corner in enumerate(corners):
        i, j, k = corner.faces
        for a, b in ((i, j), (j, k), (i, k)):
            if (b - a) % n not in (1, n - 1):
                out.setdefault((a, b), []).append(c)
    return out
