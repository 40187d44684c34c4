# SPDX-License-Identifier: GPL-3.0-or-later
"""Straight edges between extrusions: every section is one section moved along the edge.

When the chain is one straight edge (a Line, or a B-spline polyline along one) and both faces are unchanged by
translations along it (a plane containing the edge's direction, a cylinder or a
surface of extrusion whose direction is the edge's, a B-spline face that is such
an extrusion), the rolling ball is solved once, at s = 0, and every other section
is that one moved by the shift between the two section planes' origins.  The
blend is then built by the general sampling path (``build_patch``) from these
exact sections; only the ball solves are saved (the straight-edge analogue of
revolved.py).

Invariance is tested: probes on both faces, moved to both ends of the range the
blend is built over (the chain extended past the edge's ends,
blend_faces._extension), must lie on the face again with the same normal, to a
tight tolerance.  Planes and cylinders take the same test on their axis, without
the projections (the probes cost as much as the ball solves they would save on a
box edge).
"""

import numpy as np
import FreeCAD

from .chain import ChainSource
from .contact import ContactFailure
from .section import SectionEnds
from .vec3 import cross, norm, vec

# where along the built range [lo, hi] the probes are moved to (fractions)
_PROBE_FRACTIONS = (0.0, 0.55, 1.0)


def straight(curve, tol):
    """True for a Line, and for a non-rational polyline B-spline or Bezier curve (degree
    1, as ``toNurbs`` makes a box's edges) whose poles run in order along one line: the
    curve and its continuation past the ends are then that line, its tangent one
    direction everywhere."""
    kind = type(curve).__name__
    if kind == "Line":
        return True
    if kind not in ("BSplineCurve", "BezierCurve") or curve.Degree != 1 or curve.isRational():
        return False
    poles = np.array([tuple(p) for p in curve.getPoles()], dtype=float)
    chord = poles[-1] - poles[0]
    length = norm(chord)
    if not length > tol:
        return False
    axis = chord / length
    rel = poles - poles[0]
    along = rel @ axis
    off = rel - np.outer(along, axis)
    return bool(np.all(np.diff(along) > tol) and np.abs(off).max() <= tol)


def line_of(chain, tol):
    """The chain's one link when the chain is a single open straight edge, else None.

    Not an apex's crossing (Chain.span): its ball at s = 0, far past the corners and
    solved from the crossing guess, may be another ball than the one the sampling
    reaches by continuation from the corners' sections.
    """
    if chain.closed or len(chain.links) != 1 or chain.span is not None:
        return None
    link = chain.links[0]
    return link if straight(link.edge.Curve, tol) else None


def invariant(surface, points, shifts, tol, near=None):
    """True when ``surface`` (OrientedSurface) is unchanged by the ``shifts`` ((3,) each).

    Tested on the surface points nearest to ``points``: each moved by every shift
    must lie on the surface again, with the same unit normal.  near : (u, v) near
    the points (the contact's), where the projections start.
    """
    for point in points:
        uv = surface.parameter(point, near=near)
        p, n = surface.value(*uv), surface.normal(*uv)
        for shift in shifts:
            q = p + shift
            # projected from where the parameters would run on an extrusion
            w = _uv_rate(surface, uv, shift)
            uq = surface.parameter(q, near=(uv[0] + w[0], uv[1] + w[1]))
            if norm(surface.value(*uq) - q) > tol or norm(surface.normal(*uq) - n) > tol:
                return False
    return True


def elementary_invariant(surface, direction, reach, tol):
    """True / False for a plane or a cylinder moved up to ``reach`` mm along the unit
    ``direction``, None for other surfaces (probed by ``invariant``).  A plane is
    itself again when its normal is square to the direction, a cylinder when its axis
    is the direction: the same test as the probes' (a point moved ``reach`` stays
    within ``tol`` of the surface), without the projections."""
    kind = type(surface.surface).__name__
    if kind not in ("Plane", "Cylinder"):
        return None
    axis = vec(surface.surface.Axis)
    axis = axis / norm(axis)
    if kind == "Plane":
        off = abs(float(axis.dot(direction)))
    else:
        off = norm(cross(axis, direction))
    return off * reach <= tol


def _uv_rate(surface, uv, direction):
    """d(u, v) / d(length along the unit ``direction``) at ``uv`` (for any vector
    ``direction``: the parameter step along it): [S_u S_v] w = direction solved in
    least squares (exact on planes, cylinders and extrusions, whose parameters run
    linearly along their lines; a start for Newton elsewhere)."""
    su, sv = surface.surface.getDN(uv[0], uv[1], 1, 0), surface.surface.getDN(uv[0], uv[1], 0, 1)
    e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
    d = FreeCAD.Vector(float(direction[0]), float(direction[1]), float(direction[2]))
    p, q = d.dot(su), d.dot(sv)
    det = e * g - f * f
    if not det > 0.0:
        raise ArithmeticError("degenerate surface point")
    return ((g * p - f * q) / det, (e * q - f * p) / det)


class TranslatedSource:
    """A ChainSource whose sections are moved copies of the section at s = 0."""

    def __init__(self, source):
        self.base = source
        self.chain = source.chain
        self.radius = source.radius
        self.link = self.chain.links[0]
        self.curve = self.link.edge.Curve
        self.t0 = self.link.t_of(0.0)
        self.origin0 = vec(self.curve.value(self.t0))
        self.direction = self.link.spine.plane(self.t0)[1]
        # build_patch asks for the same midpoint sections again on every refinement
        # pass and after the relaxation: move each one once
        self._cache = {}
        self._start()

    def _start(self):
        """The section at s = 0 and its contacts' parameter rates along the edge."""
        self.ends0 = e = self.base.section(0.0, 0)
        surfaces = self.link.surfaces
        self._rates = tuple(_uv_rate(surface, np.array(uv, dtype=float), self.direction)
                            for surface, uv in zip(surfaces, (e.uv1, e.uv2)))

    @property
    def side(self):
        return self.base.side

    @property
    def continuity(self):
        return self.base.continuity

    @property
    def ball_offset(self):
        return self.base.ball_offset

    def hold_g2_rows(self, ball_offset=0.0):
        """As ChainSource.hold_g2_rows: the base's sections are remade, so is s = 0's."""
        self.base.hold_g2_rows(ball_offset)
        self._cache.clear()
        self._start()

    def link_index(self, s, prefer=None):
        return 0

    def _contact_uv(self, k, uv0, point, along):
        """Face parameters of the moved contact ``point`` on face ``k``, ``along`` mm
        from s = 0's: linear along the edge, then refined where the face's
        parametrization may not be (bounded surfaces: B-spline and extrusion faces)."""
        surface = self.link.surfaces[k]
        uv = (uv0[0] + self._rates[k][0] * along, uv0[1] + self._rates[k][1] * along)
        if not surface.unbounded:
            uv = surface.parameter(point, near=uv)
        return (float(uv[0]), float(uv[1]))

    def section(self, s, link=None):
        found = self._cache.get(s)
        if found is not None:
            return found
        t = self.link.t_of(s)
        # the shift of the section planes' origins (the edge's points, extrapolated
        # past its ends as the spine does)
        shift = vec(self.curve.value(t)) - self.origin0
        e = self.ends0
        p1, p2 = e.p1 + shift, e.p2 + shift
        along = float(shift.dot(self.direction))
        uv1 = self._contact_uv(0, e.uv1, p1, along)
        uv2 = self._contact_uv(1, e.uv2, p2, along)
        found = self._cache[s] = SectionEnds(p1, e.n1, e.d1, e.k1, p2, e.n2, e.d2, e.k2,
                                             e.a1, e.a2, e.ball_curvature, uv1, uv2)
        return found

    def sides(self, s, link=None):
        return self.base.sides(s, 0)


def _shifts(link, ext, origin0):
    """Shifts (3,) from the section plane at s = 0 to a few along the whole built range."""
    lo = min(0.0, -ext[0])
    hi = max(link.s1, link.s1 + ext[1])
    curve = link.edge.Curve
    return [vec(curve.value(link.t_of(lo + f * (hi - lo)))) - origin0
            for f in _PROBE_FRACTIONS]


def _face_invariant(surface, probes, uv, shifts, direction, tol):
    found = elementary_invariant(surface, direction, max(norm(d) for d in shifts), tol)
    return invariant(surface, probes, shifts, tol, near=uv) if found is None else found


def translated_source(source, ext):
    """TranslatedSource for one straight edge between faces invariant along it, else None.

    ext : (start, end) arc length the blend is built past the chain's ends
    (blend_faces._extension; negative where it stops short).
    """
    if not isinstance(source, ChainSource):
        return None
    r = source.radius
    tol = 1e-10 * max(1.0, r)
    link = line_of(source.chain, tol)
    if link is None:
        return None
    try:
        ends = source.section(0.0, 0)
    except (ContactFailure, ArithmeticError):
        return None             # the general path meets (and reports) it
    t0 = link.t_of(0.0)
    direction = link.spine.plane(t0)[1]
    shifts = _shifts(link, ext, vec(link.edge.Curve.value(t0)))
    probes1 = [ends.p1, ends.p1 + r * ends.d1, ends.p1 - r * ends.d1]
    probes2 = [ends.p2, ends.p2 + r * ends.d2, ends.p2 - r * ends.d2]
    try:
        ok = (_face_invariant(link.surfaces[0], probes1, ends.uv1, shifts, direction, tol) and
              _face_invariant(link.surfaces[1], probes2, ends.uv2, shifts, direction, tol))
        return TranslatedSource(source) if ok else None
    except ArithmeticError:
        return None
