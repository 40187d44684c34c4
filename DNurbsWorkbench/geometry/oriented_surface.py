# SPDX-License-Identifier: GPL-3.0-or-later
"""Local differential geometry of a face's surface with the face's orientation.

The rounding construction works on the (unbounded) surface underneath a face:
the rolling ball may touch it slightly outside the face near the edge ends.
``OrientedSurface`` wraps ``face.Surface`` and flips the normal when the face is
``Reversed`` so that every normal here is the solid's outward normal.
"""

import numpy as np


def _vec(v):
    return np.array((v.x, v.y, v.z), dtype=float)


class OrientedSurface:
    """The surface of ``face`` with outward unit normals.

    All points and vectors are (3,) float arrays; parameters are floats.
    """

    def __init__(self, face):
        self.face = face
        self.surface = face.Surface
        self.sign = -1.0 if face.Orientation == "Reversed" else 1.0

    def value(self, u, v):
        return _vec(self.surface.value(u, v))

    def derivatives(self, u, v):
        """(S_u, S_v, S_uu, S_uv, S_vv), each (3,)."""
        s = self.surface
        return (_vec(s.getDN(u, v, 1, 0)), _vec(s.getDN(u, v, 0, 1)),
                _vec(s.getDN(u, v, 2, 0)), _vec(s.getDN(u, v, 1, 1)),
                _vec(s.getDN(u, v, 0, 2)))

    def frame(self, u, v):
        """Point, unit outward normal n and its derivatives n_u, n_v (Weingarten)."""
        point = self.value(u, v)
        su, sv, suu, suv, svv = self.derivatives(u, v)
        cross = np.cross(su, sv)
        length = np.linalg.norm(cross)
        if length < 1e-14:
            raise ArithmeticError("degenerate surface point")
        unit = cross / length
        # derivative of the unit vector N/|N| is (N' - (N'.m) m) / |N|, N = S_u x S_v
        dcross_u = np.cross(suu, sv) + np.cross(su, suv)
        dcross_v = np.cross(suv, sv) + np.cross(su, svv)
        n = self.sign * unit
        n_u = self.sign * (dcross_u - dcross_u.dot(unit) * unit) / length
        n_v = self.sign * (dcross_v - dcross_v.dot(unit) * unit) / length
        return point, n, (su, sv), (n_u, n_v)

    def normal(self, u, v):
        su, sv = self.derivatives(u, v)[:2]
        cross = np.cross(su, sv)
        return self.sign * cross / np.linalg.norm(cross)

    def normal_curvature(self, u, v, direction):
        """kappa = II(w, w) / I(w, w) for the tangent ``direction`` w (3,), outward normal."""
        su, sv, suu, suv, svv = self.derivatives(u, v)
        cross = np.cross(su, sv)
        n = self.sign * cross / np.linalg.norm(cross)
        metric = np.array([[su.dot(su), su.dot(sv)], [su.dot(sv), sv.dot(sv)]])
        a, b = np.linalg.solve(metric, np.array([su.dot(direction), sv.dot(direction)]))
        first = a * a * metric[0, 0] + 2 * a * b * metric[0, 1] + b * b * metric[1, 1]
        second = a * a * suu.dot(n) + 2 * a * b * suv.dot(n) + b * b * svv.dot(n)
        return second / first

    def parameter(self, point):
        """(u, v) of the orthogonal projection of ``point`` (3,) onto the surface."""
        import FreeCAD
        return self.surface.parameter(FreeCAD.Vector(*point))
