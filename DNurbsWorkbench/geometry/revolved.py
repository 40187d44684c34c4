# SPDX-License-Identifier: GPL-3.0-or-later
"""Rims of solids of revolution: every section is one section turned about the axis.

When the chain is one full circle and both faces are symmetric about the
circle's axis (a plane square to it, a coaxial cylinder, cone, sphere, torus or
surface of revolution), the rolling ball is solved once and every other section
is that one turned by the angle between the two section planes.  The blend is
then built by the general sampling path (``build_patch``) from these exact
sections; only the ball solves are saved.

A rational (exactly revolved) blend would need C1 knots along the rim, which
OpenCASCADE's curve-on-surface projection fits poorly when the faces are split,
so the non-rational sampled form is kept.
"""

import math

import numpy as np

from .section import SectionEnds
from .vec3 import cross, norm, vec


def axis_of(chain):
    """(centre (3,), unit axis (3,)) when the chain is a single full circle, else None."""
    if not chain.closed or len(chain.links) != 1:
        return None
    curve = chain.links[0].edge.Curve
    if type(curve).__name__ != "Circle":
        return None
    return vec(curve.Center), vec(curve.Axis) / norm(vec(curve.Axis))


def rotate(point, centre, axis, angle):
    """``point`` (3,) turned by ``angle`` about the line (centre, axis) (Rodrigues)."""
    p = point - centre
    c, s = math.cos(angle), math.sin(angle)
    return centre + p * c + cross(axis, p) * s + axis * axis.dot(p) * (1.0 - c)


def symmetric(surface, points, centre, axis, tol):
    """True when ``surface`` (OrientedSurface) is unchanged by turns about the axis.

    Tested on the surface points nearest to ``points``, each turned by four angles.
    """
    for point in points:
        p = surface.value(*surface.parameter(point))
        for angle in (0.9, 2.3, 4.1, 5.6):
            q = rotate(p, centre, axis, angle)
            u, v = surface.parameter(q)
            if norm(surface.value(u, v) - q) > tol:
                return False
    return True


def _turn_terms(e, centre, axis):
    """(E, X, Q, C), each (6, 3), for turning the section ``e`` (SectionEnds): its
    vectors p1 - c, n1, d1, p2 - c, n2, d2 turned by angle a about the unit ``axis``
    through ``centre`` c are E cos a + X sin a + Q (1 - cos a) + C (Rodrigues:
    X = axis x E, Q = axis (axis . E), C the centre on the points' rows)."""
    E = np.array((e.p1 - centre, e.n1, e.d1, e.p2 - centre, e.n2, e.d2), dtype=float)
    X = np.cross(axis, E)
    Q = np.outer(E @ axis, axis)
    C = np.zeros((6, 3))
    C[0] = C[3] = centre
    return E, X, Q, C


class RevolvedSource:
    """A ChainSource whose sections are turned copies of the section at s = 0."""

    def __init__(self, source, centre, axis):
        self.base = source
        self.chain = source.chain
        self.radius = source.radius
        self.centre, self.axis = centre, axis
        link = source.chain.links[0]
        self.link = link
        self.t0 = link.t_of(0.0)
        self.ends0 = source.section(0.0, 0)
        # the circle's parameter is its angle about its own axis
        self.sense = 1.0
        # build_patch asks for the same midpoint sections again on every refinement
        # pass and after the relaxation: turn each one once
        self._cache = {}
        self._terms = _turn_terms(self.ends0, centre, axis)

    def link_index(self, s, prefer=None):
        return 0

    def section(self, s, link=None):
        found = self._cache.get(s)
        if found is not None:
            return found
        angle = (self.link.t_of(s) - self.t0) * self.sense
        c, s_ = math.cos(angle), math.sin(angle)
        # Rodrigues on the six vectors at once, its three terms made once
        # (``_turn_terms``): a section per sample of every rim
        E, X, Q, C = self._terms
        p1, n1, d1, p2, n2, d2 = E * c + X * s_ + Q * (1.0 - c) + C
        e = self.ends0
        found = self._cache[s] = SectionEnds(p1, n1, d1, e.k1, p2, n2, d2, e.k2,
                                             e.a1, e.a2, e.ball_curvature)
        return found

    def sides(self, s, link=None):
        return self.base.sides(s, 0)


def revolved_source(source):
    """RevolvedSource for a symmetric rim, else None."""
    found = axis_of(source.chain)
    if found is None:
        return None
    centre, axis = found
    link = source.chain.links[0]
    ends = source.section(0.0, 0)
    tol = 1e-10 * max(1.0, source.radius)
    r = source.radius
    probes1 = [ends.p1, ends.p1 + r * ends.d1, ends.p1 - r * ends.d1]
    probes2 = [ends.p2, ends.p2 + r * ends.d2, ends.p2 - r * ends.d2]
    if not (symmetric(link.surfaces[0], probes1, centre, axis, tol) and
            symmetric(link.surfaces[1], probes2, centre, axis, tol)):
        return None
    return RevolvedSource(source, centre, axis)
