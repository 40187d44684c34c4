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
        # an offset surface's getDN(u, v, 1, 0) is wrong in FreeCAD 0.20 / OCCT 7.6
        # (order 1 off finite differences of value(); getDN(u, v, 0, 1) agrees):
        # Newton's method cannot work on it; its projections keep the former path
        self.offset = kind == "OffsetSurface"
        self.revolution = kind == "SurfaceOfRevolution"
        self._analytic = False          # not asked yet (None: there is none)
        self._native = False
        # the last foot point ``foot`` found: the start of the next projection
        # when a caller projects a sequence of points and has no better guess
        self.last_foot = None
        self._box = None                # parameter box for Newton's acceptance test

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
            every call; 90 us on a surface of revolution) is needed only when
            that start does not pass ``_newton``'s test.  In a periodic direction
            the answer may then differ from OpenCASCADE's by whole periods.
        """
        found = self._project(point, tol, max_iter, near, None)
        return found if len(found) == 2 else found[:2]

    def foot(self, point, tol=1e-13, max_iter=12, near=None, reach=None):
        """(u, v, S, S_u, S_v) of the projection of ``point`` (see ``parameter``):
        the foot point and its first derivatives (FreeCAD.Vector) come with it,
        as Newton's method has them anyway.

        reach : the largest |S - x| accepted from Newton's method started at
            ``near`` (None: any); with a mere guess for ``near`` (``last_foot``)
            a bound on the distance keeps a local foot on another fold of the
            surface from being taken for the nearest one.
        """
        found = self._project(point, tol, max_iter, near, reach)
        if len(found) == 2:
            u, v = found
            s = self.surface
            return u, v, s.value(u, v), s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
        return found

    def _project(self, point, tol, max_iter, near, reach):
        """``_newton``'s (u, v, S, S_u, S_v) when it passes, else (u, v) from
        OpenCASCADE's projection (refined where bounded); sets ``last_foot``."""
        x = FreeCAD.Vector(float(point[0]), float(point[1]), float(point[2]))
        if near is not None and not self.unbounded:
            # (an offset surface: the former Gauss-Newton refinement, see __init__)
            found = (self._refine(x, near[0], near[1], tol, 3 * max_iter) if self.offset
                     else self._newton(x, near[0], near[1], tol))
            if found is not None and reach is not None and \
                    self.surface.value(found[0], found[1]).distanceToPoint(x) > reach:
                found = None
            if found is not None:
                self.last_foot = (found[0], found[1])
                return found
        u, v = self.surface.parameter(x)
        if not self.unbounded:
            refined = self._refine(x, u, v, tol, max_iter)
            if refined is not None:
                u, v = refined
        self.last_foot = (u, v)
        return u, v

    def _grown_box(self):
        """(u_lo, u_hi, v_lo, v_hi, margin_u, margin_v): the parameter box grown by
        5 % of its size on every side, infinite in a periodic direction (any u is
        the same point modulo a period)."""
        if self._box is None:
            s = self.surface
            u0, u1, v0, v1 = s.bounds()
            mu, mv = 0.05 * (u1 - u0), 0.05 * (v1 - v0)
            if s.isUPeriodic():
                u0, u1, mu = -math.inf, math.inf, 0.0
            if s.isVPeriodic():
                v0, v1, mv = -math.inf, math.inf, 0.0
            self._box = (u0 - mu, u1 + mu, v0 - mv, v1 + mv, mu, mv)
        return self._box

    def _inside(self, u, v, u_start, v_start):
        """True when (u, v) lies in the grown parameter box (``_grown_box``) or
        no farther outside it than the start and the margin."""
        lo_u, hi_u, lo_v, hi_v, mu, mv = self._grown_box()
        return (min(lo_u, u_start - mu) <= u <= max(hi_u, u_start + mu) and
                min(lo_v, v_start - mv) <= v <= max(hi_v, v_start + mv))

    def _start(self, x, u, v):
        """Newton's start on a surface of revolution (u the angle about its axis)
        from the guess (u, v): the guess is turned about the axis to the
        azimuth of ``x``, which leaves the profile parameter v to Newton."""
        s = self.surface
        axis, origin = s.Direction, s.Location
        p = s.value(u, v) - origin
        q = x - origin
        p = p - axis * p.dot(axis)
        q = q - axis * q.dot(axis)
        scale = max(1.0, x.Length)
        if p.Length < 1e-9 * scale or q.Length < 1e-9 * scale:
            return u, v                 # on the axis: no azimuth
        return u + math.atan2(p.cross(q).dot(axis), p.dot(q)), v

    def _newton(self, x, u, v, tol, max_iter=8):
        """(u, v, S, S_u, S_v) of the foot of ``x`` by Newton's method on
        f = |S(u, v) - x|^2 / 2 from (u, v), or None unless it passes a strict test:
        f falls at every step, the step becomes negligible (3D length below
        ``tol`` max(1, |x|)) within ``max_iter`` steps, S - x is then orthogonal
        to S_u and S_v, f has a minimum there (not a maximum), and (u, v) stays
        inside the box of the non-periodic directions, grown to take in the start
        (the caller's contact may already lie on the continued surface past the
        face's edge) and a twentieth of its size: OpenCASCADE's projection, the
        fallback, decides anywhere else."""
        s = self.surface
        if self.revolution:
            u, v = self._start(x, u, v)
        scale = tol * max(1.0, x.Length)
        hessian = False                 # Gauss-Newton steps while they contract fast
        last = math.inf
        u_start, v_start = u, v
        foot = s.value(u, v)
        r = foot - x
        dist = r.Length
        for k in range(max_iter):
            su, sv = s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1)
            e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
            p, q = -r.dot(su), -r.dot(sv)
            det = e * g - f * f
            if det <= 1e-24 * e * g:
                return None
            # the Gauss-Newton step (curvature terms dropped) measures convergence:
            # it differs from Newton's by a factor 1 + O(|S - x| kappa)
            du, dv = (g * p - f * q) / det, (e * q - f * p) / det
            root_e, root_g = math.sqrt(e), math.sqrt(g)
            step = abs(du) * root_e + abs(dv) * root_g
            if step < scale:
                # orthogonality of the residual, relative to the surface's size
                if abs(p) / root_e + abs(q) / root_g > 1e3 * scale:
                    return None
                box = self._box or self._grown_box()
                if not (box[0] <= u <= box[1] and box[2] <= v <= box[3]) and \
                        not self._inside(u, v, u_start, v_start):
                    return None
                # a minimum of the distance, not a maximum or saddle (the far side
                # of a closed surface): the Hessian of f positive definite.  Steps
                # that contracted show it (Gauss-Newton's rate |S - x| kappa < 1e-3,
                # Newton's steps test it), so only a start taken as it is needs
                # the test, and not near the surface (H = I + O(|S - x| kappa))
                if k == 0 and dist > 1e-6 * max(1.0, x.Length) and \
                        not self._hessian_positive(u, v, r, e, f, g):
                    return None
                return u, v, foot, su, sv
            # Gauss-Newton converges linearly at the rate |S - x| kappa: fast near
            # the surface or where it is flat, without S_ij; once a step is not
            # 1/1000 of the one before, Newton's step (the Hessian of f adds the
            # curvature terms (S - x) . S_ij) converges quadratically
            hessian = hessian or step > 1e-3 * last
            last = step
            if hessian:
                a, b, c = self._hessian(u, v, r, e, f, g)
                det = a * c - b * b
                if a <= 0.0 or det <= 0.0:
                    return None         # not near a minimum of the distance
                du, dv = (c * p - b * q) / det, (a * q - b * p) / det
            foot_new = s.value(u + du, v + dv)
            r_new = foot_new - x
            d_new = r_new.Length
            if d_new > dist + scale:
                return None
            u, v, foot, r, dist = u + du, v + dv, foot_new, r_new, d_new
        return None

    def _hessian(self, u, v, r, e, f, g):
        """The Hessian (a, b, c) = [[a, b], [b, c]] of f = |S - x|^2 / 2 at (u, v):
        the first fundamental form (e, f, g) plus (S - x) . S_ij, r = S - x."""
        s = self.surface
        return (e + r.dot(s.getDN(u, v, 2, 0)), f + r.dot(s.getDN(u, v, 1, 1)),
                g + r.dot(s.getDN(u, v, 0, 2)))

    def _hessian_positive(self, u, v, r, e, f, g):
        a, b, c = self._hessian(u, v, r, e, f, g)
        return a > 0.0 and a * c - b * b > 0.0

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
