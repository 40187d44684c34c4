# SPDX-License-Identifier: GPL-3.0-or-later
"""Local differential geometry of a face's surface with the face's orientation.

The rounding construction works on the (unbounded) surface underneath a face:
the rolling ball may touch it slightly outside the face near the edge ends.
``OrientedSurface`` wraps ``face.Surface`` and flips the normal when the face is
``Reversed`` so that every normal here is the solid's outward normal.
"""

import math

import FreeCAD

from . import analytic_surface, native_surface
from .vec3 import vec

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
        kind = type(self.surface).__name__
        self.unbounded = kind in _UNBOUNDED
        # a plane's second derivatives are exactly zero: every normal curvature is 0
        self.flat = kind == "Plane"
        self._analytic = False          # not asked yet (None: there is none)
        self._native = False

    @property
    def analytic(self):
        """The C++ evaluator of this surface with this orientation
        (``_dnurbs.AnalyticSurface``), or None for other surface types or without
        the compiled solver; made on first use (the contact solves need it, the
        other users of an OrientedSurface not)."""
        if self._analytic is False:
            self._analytic = analytic_surface.describe(self.surface, self.sign)
        return self._analytic

    @property
    def native(self):
        """The C++ evaluator the contact solvers use: ``analytic`` for an
        elementary surface, ``_dnurbs.OrientedBSplineSurface`` for a B-spline
        surface, else None; made on first use."""
        if self._native is False:
            self._native = native_surface.describe(self.surface, self.sign, self.analytic)
        return self._native

    # The arithmetic runs on FreeCAD vectors (C++) and floats: on (3,) numpy arrays
    # every operation costs about a microsecond, the evaluation itself a third of that.

    def value(self, u, v):
        return vec(self.surface.value(u, v))

    def _unit_normal(self, su, sv):
        """Outward unit normal (FreeCAD.Vector) and |S_u x S_v|."""
        normal = su.cross(sv)
        length = normal.Length
        if length < 1e-14:
            raise ArithmeticError("degenerate surface point")
        return normal * (self.sign / length), length

    def derivatives(self, u, v):
        """(S_u, S_v, S_uu, S_uv, S_vv), each (3,)."""
        s = self.surface
        return (vec(s.getDN(u, v, 1, 0)), vec(s.getDN(u, v, 0, 1)),
                vec(s.getDN(u, v, 2, 0)), vec(s.getDN(u, v, 1, 1)),
                vec(s.getDN(u, v, 0, 2)))

    def frame(self, u, v):
        """Point, unit outward normal n and its derivatives n_u, n_v (Weingarten)."""
        p, n, su, sv, n_u, n_v = self.frame_vectors(u, v)
        return (vec(p), vec(n), (vec(su), vec(sv)), (vec(n_u), vec(n_v)))

    def offset_frame(self, u, v, offset):
        """Point p, unit outward normal n, the offset point c = p - offset n and its
        derivatives c_u, c_v, all FreeCAD.Vector: the ball contact's Newton steps need
        only these, and staying in FreeCAD vectors saves a numpy array per vector."""
        p, n, su, sv, n_u, n_v = self.frame_vectors(u, v)
        return p, n, p - n * offset, su - n_u * offset, sv - n_v * offset

    def frame_vectors(self, u, v):
        """(S, n, S_u, S_v, n_u, n_v) as FreeCAD.Vector (see ``frame``)."""
        s = self.surface
        su, sv = s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
        suu, suv, svv = s.getDN(u, v, 2, 0), s.getDN(u, v, 1, 1), s.getDN(u, v, 0, 2)
        n, length = self._unit_normal(su, sv)
        # derivative of the unit vector N/|N| is (N' - (N'.m) m) / |N|, N = S_u x S_v
        dcross_u = suu.cross(sv) + su.cross(suv)
        dcross_v = suv.cross(sv) + su.cross(svv)
        k = self.sign / length
        n_u = (dcross_u - n * dcross_u.dot(n)) * k
        n_v = (dcross_v - n * dcross_v.dot(n)) * k
        return s.value(u, v), n, su, sv, n_u, n_v

    def normal(self, u, v):
        s = self.surface
        return vec(self._unit_normal(s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1))[0])

    def _forms(self, u, v):
        """First and second fundamental forms ((E, F, G), (L, M, N)), outward normal."""
        s = self.surface
        su, sv = s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
        n, _ = self._unit_normal(su, sv)
        return ((su.dot(su), su.dot(sv), sv.dot(sv)),
                (s.getDN(u, v, 2, 0).dot(n), s.getDN(u, v, 1, 1).dot(n),
                 s.getDN(u, v, 0, 2).dot(n)), su, sv)

    def normal_curvature(self, u, v, direction):
        """kappa = II(w, w) / I(w, w) for the tangent ``direction`` w ((3,) or a
        FreeCAD.Vector), outward normal."""
        if self.flat:
            return 0.0
        (e, f, g), (l, m, n), su, sv = self._forms(u, v)
        w = direction if isinstance(direction, FreeCAD.Vector) else \
            FreeCAD.Vector(float(direction[0]), float(direction[1]), float(direction[2]))
        p, q = su.dot(w), sv.dot(w)
        det = e * g - f * f
        a, b = (g * p - f * q) / det, (e * q - f * p) / det
        return (a * a * l + 2 * a * b * m + b * b * n) / (a * a * e + 2 * a * b * f + b * b * g)

    def principal_curvatures(self, u, v):
        """(kappa_min, kappa_max) with the outward normal's sign (1/mm)."""
        (e, f, g), (l, m, n), _, _ = self._forms(u, v)
        # eigenvalues of the shape operator I^-1 II: k^2 det I - k (E N - 2 F M + G L)
        # + det II = 0
        det_i = e * g - f * f
        mean = 0.5 * (e * n - 2 * f * m + g * l) / det_i
        gauss = (l * n - m * m) / det_i
        root = math.sqrt(max(mean * mean - gauss, 0.0))
        return mean - root, mean + root

    def parameter(self, point, tol=1e-13, max_iter=12, near=None):
        """(u, v) of the orthogonal projection of ``point`` (3,) onto the surface.

        OpenCASCADE's projection stays inside a bounded surface's domain; the
        blend is built a little past the edge ends, where it needs the face's
        surface continued, so for bounded surfaces the foot point is refined by
        Newton's method on (S - x) . S_u = (S - x) . S_v = 0 without bounds
        (B-spline evaluation extrapolates the end spans).

        near : (u, v) of a nearby foot point (the previous one of a sequence);
            Newton's method then starts there and OpenCASCADE's projection (about
            a millisecond on a B-spline surface, which builds a search grid on
            every call) is needed only when that start does not converge.
        """
        x = FreeCAD.Vector(float(point[0]), float(point[1]), float(point[2]))
        if near is not None and not self.unbounded:
            found = self._refine(x, near[0], near[1], tol, 3 * max_iter)
            if found is not None:
                return found
        u, v = self.surface.parameter(x)
        if self.unbounded:
            return u, v
        found = self._refine(x, u, v, tol, max_iter)
        return found if found is not None else (u, v)

    def _refine(self, x, u, v, tol, max_iter):
        """Gauss-Newton on |S(u, v) - x|^2 from (u, v), each step kept only while the
        distance falls; (u, v) once the step is negligible, None if it never is."""
        s = self.surface
        r = s.value(u, v) - x
        dist = r.Length
        scale = tol * max(1.0, x.Length)
        for _ in range(max_iter):
            su, sv = s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
            e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
            p, q = -r.dot(su), -r.dot(sv)
            det = e * g - f * f
            if det <= 0.0:
                return None
            du, dv = (g * p - f * q) / det, (e * q - f * p) / det
            if abs(du) * math.sqrt(e) + abs(dv) * math.sqrt(g) < scale:
                return u, v
            r_new = s.value(u + du, v + dv) - x
            d_new = r_new.Length
            if d_new > dist + scale:
                return None
            u, v, r, dist = u + du, v + dv, r_new, d_new
        return None
