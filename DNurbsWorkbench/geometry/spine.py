# SPDX-License-Identifier: GPL-3.0-or-later
"""The rolling ball along one edge: cross-section planes and their contacts.

The spine is parametrized by the edge curve's own parameter t.  The plane of
section t passes through the edge point e(t) perpendicular to the tangent e'(t);
beyond the edge's ends the curve (and the faces' surfaces) are extended, so that
the blend can be cut by the end faces afterwards.
"""

import bisect
import math

import numpy as np

from .contact import ContactFailure, solve_ball
from .edge_kind import EdgeSides
from .call_cache import oriented
from .vec3 import vec, norm



class Spine:
    """Rolling ball of ``radius`` between ``face1`` and ``face2`` along ``edge``.

    ``contact(t)`` returns the BallContact in section t (memoised; the nearest
    solved section seeds Newton's method, so callers may ask in any order).

    side : +1 / -1 for a curve that bounds neither face (where the surfaces of two
    faces that share only a vertex cross, apex_plan.py): the edge's shape is then
    not read from the faces, and ``shape`` is None.
    """

    def __init__(self, edge, face1, face2, radius, name="Edge", side=None, sides=None):
        self.edge = edge
        self.curve = edge.Curve
        self.first, self.last = edge.ParameterRange
        self.closed = edge.isClosed()
        self.face1, self.face2 = face1, face2
        self.radius = float(radius)
        self.name = name
        if side is None:
            # sides: the EdgeSides of edge, face1, face2 when the caller has it
            self.sides = sides or EdgeSides(edge, face1, face2)
            self.s1, self.s2 = self.sides.surfaces
            self.shape = self.sides.at(0.5 * (self.first + self.last))
            self.side = 1.0 if self.shape.convex else -1.0
        else:
            self.s1, self.s2 = oriented(face1), oriented(face2)
            self.sides = None
            self.shape, self.side = None, float(side)
        self._params = []
        self._solutions = []

    @property
    def period(self):
        return self.last - self.first

    def _curve_point(self, t):
        """Edge point and derivative (3,), (3,); past the ends the curve extrapolates."""
        point, d1 = self.curve.getD1(t)[:2]
        return vec(point), vec(d1)

    def plane(self, t):
        """(origin, unit axis) of section t, both (3,)."""
        origin, axis = self._curve_point(t)
        return origin, axis / norm(axis)

    def speed(self, t):
        """|e'(t)| in mm per unit parameter."""
        return float(norm(self._curve_point(t)[1]))

    def _first_guess(self, t):
        """(u1, v1, u2, v2) from the planar-wedge formula at the nearest edge point."""
        if self.shape is None:
            return self._crossing_guess(t)
        tc = min(max(t, self.first), self.last)
        shape = self.sides.at(tc)
        offset = self.radius / math.tan(0.5 * shape.angle)
        origin, _ = self.plane(t)
        q1 = origin + offset * shape.m1
        q2 = origin + offset * shape.m2
        return np.r_[self.s1.parameter(q1), self.s2.parameter(q2)]

    def _crossing_guess(self, t):
        """(u1, v1, u2, v2) for a curve on both surfaces: the ball between the tangent
        planes there, centre x from the curve point with x . n_i = -side r."""
        origin, _ = self.plane(t)
        n1 = self.s1.normal(*self.s1.parameter(origin))
        n2 = self.s2.normal(*self.s2.parameter(origin))
        x = -self.side * self.radius * (n1 + n2) / (1.0 + float(n1.dot(n2)))
        q1 = origin + x + self.side * self.radius * n1
        q2 = origin + x + self.side * self.radius * n2
        return np.r_[self.s1.parameter(q1), self.s2.parameter(q2)]

    def contact(self, t):
        """BallContact in section t; raises ContactFailure if there is no ball."""
        i = bisect.bisect_left(self._params, t)
        if i < len(self._params) and self._params[i] == t:
            return self._solutions[i][0]
        guesses = []
        for j in (i - 1, i):
            if 0 <= j < len(self._params):
                guesses.append((abs(self._params[j] - t), self._solutions[j][1]))
        guesses.sort(key=lambda g: g[0])
        candidates = [g[1] for g in guesses] + [None]
        origin, axis = self.plane(t)
        error = None
        for guess in candidates:
            if guess is None:
                guess = self._first_guess(t)
            try:
                ball, x = solve_ball(self.s1, self.s2, self.radius, self.side, origin, axis, guess)
            except ContactFailure as exc:
                error = exc
                continue
            self._params.insert(i, t)
            self._solutions.insert(i, (ball, x))
            return ball
        raise error
