# SPDX-License-Identifier: GPL-3.0-or-later
"""Local differential geometry of a face's surface with the face's orientation.

The rounding construction works on the (unbounded) surface underneath a face:
the rolling ball may touch it slightly outside the face near the edge ends.
``OrientedSurface`` wraps ``face.Surface`` and flips the normal when the face is
``Reversed`` so that every normal here is the solid's outward normal.
"""

import numpy as np
import FreeCAD

from .vec3 import vec, cross, norm

# surfaces whose projection OpenCASCADE does not clamp to a parameter box
_UNBOUNDED = ("Plane", "Cylinder", "Cone", "Sphere", "Toroid")



class OrientedSurface:
    """The surface of ``face`` with outward unit normals.

    All points and vectors are (3,) float arrays; parameters are floats.
    """

    def __init__(self, face):
        self.face = face
        self.surface = face.Surface
        self.sign = -1.0 if face.Orientation == "Reversed" else 1.0
        self.unbounded = type(self.surface).__name__ in _UNBOUNDED

    def value(self, u, v):
        return vec(self.surface.value(u, v))

    def derivatives(self, u, v):
        """(S_u, S_v, S_uu, S_uv, S_vv), each (3,)."""
        s = self.surface
        return (vec(s.getDN(u, v, 1, 0)), vec(s.getDN(u, v, 0, 1)),
                vec(s.getDN(u, v, 2, 0)), vec(s.getDN(u, v, 1, 1)),
                vec(s.getDN(u, v, 0, 2)))

    def frame(self, u, v):
        """Point, unit outward normal n and its derivatives n_u, n_v (Weingarten)."""
        point = self.value(u, v)
        su, sv, suu, suv, svv = self.derivatives(u, v)
        normal_vec = cross(su, sv)
        length = norm(normal_vec)
        if length < 1e-14:
            raise ArithmeticError("degenerate surface point")
        unit = normal_vec / length
        # derivative of the unit vector N/|N| is (N' - (N'.m) m) / |N|, N = S_u x S_v
        dcross_u = cross(suu, sv) + cross(su, suv)
        dcross_v = cross(suv, sv) + cross(su, svv)
        n = self.sign * unit
        n_u = self.sign * (dcross_u - dcross_u.dot(unit) * unit) / length
        n_v = self.sign * (dcross_v - dcross_v.dot(unit) * unit) / length
        return point, n, (su, sv), (n_u, n_v)

    def normal(self, u, v):
        su, sv = self.derivatives(u, v)[:2]
        normal_vec = cross(su, sv)
        return self.sign * normal_vec / norm(normal_vec)

    def normal_curvature(self, u, v, direction):
        """kappa = II(w, w) / I(w, w) for the tangent ``direction`` w (3,), outward normal."""
        su, sv, suu, suv, svv = self.derivatives(u, v)
        normal_vec = cross(su, sv)
        n = self.sign * normal_vec / norm(normal_vec)
        metric = np.array([[su.dot(su), su.dot(sv)], [su.dot(sv), sv.dot(sv)]])
        a, b = np.linalg.solve(metric, np.array([su.dot(direction), sv.dot(direction)]))
        first = a * a * metric[0, 0] + 2 * a * b * metric[0, 1] + b * b * metric[1, 1]
        second = a * a * suu.dot(n) + 2 * a * b * suv.dot(n) + b * b * svv.dot(n)
        return second / first

    def principal_curvatures(self, u, v):
        """(kappa_min, kappa_max) with the outward normal's sign (1/mm)."""
        su, sv, suu, suv, svv = self.derivatives(u, v)
        normal_vec = cross(su, sv)
        n = self.sign * normal_vec / norm(normal_vec)
        first = np.array([[su.dot(su), su.dot(sv)], [su.dot(sv), sv.dot(sv)]])
        second = np.array([[suu.dot(n), suv.dot(n)], [suv.dot(n), svv.dot(n)]])
        # the shape operator I^-1 II has the principal curvatures as eigenvalues
        values = np.linalg.eigvals(np.linalg.solve(first, second)).real
        return float(values.min()), float(values.max())

    def parameter(self, point, tol=1e-13, max_iter=12):
        """(u, v) of the orthogonal projection of ``point`` (3,) onto the surface.

        OpenCASCADE's projection stays inside a bounded surface's domain; the
        blend is built a little past the edge ends, where it needs the face's
        surface continued, so for bounded surfaces the foot point is refined by
        Newton's method on (S - x) . S_u = (S - x) . S_v = 0 without bounds
        (B-spline evaluation extrapolates the end spans).
        """
        u, v = self.surface.parameter(FreeCAD.Vector(*point))
        if self.unbounded:
            return u, v
        x = np.asarray(point, dtype=float)
        r = self.value(u, v) - x
        dist = norm(r)
        for _ in range(max_iter):
            su, sv = self.derivatives(u, v)[:2]
            # Gauss-Newton on |S - x|^2, accepted only while the distance decreases
            h = np.array([[su.dot(su), su.dot(sv)], [su.dot(sv), sv.dot(sv)]])
            try:
                du, dv = np.linalg.solve(h, -np.array([r.dot(su), r.dot(sv)]))
            except np.linalg.LinAlgError:
                break
            r_new = self.value(u + du, v + dv) - x
            d_new = norm(r_new)
            if d_new >= dist:
                break
            u, v, r, dist = u + du, v + dv, r_new, d_new
            if abs(du) * norm(su) + abs(dv) * norm(sv) < \
                    tol * max(1.0, norm(x)):
                break
        return u, v
