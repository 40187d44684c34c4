# SPDX-License-Identifier: GPL-3.0-or-later
"""Checks before rounding: the arguments, the edges' shape, and whether the ball fits.

Each refusal is a RoundError naming the edge or vertex and the reason.
"""

import math

import numpy as np
import Part

from .contact import ContactFailure
from .errors import RadiusTooLarge, RoundError
from .face_domain import FaceDomain
from .call_cache import oriented, per_face
from .spine import Spine

CONTINUITIES = ("G1", "G2")


def check_arguments(shape, radius, continuity):
    if not isinstance(shape, Part.Shape) or shape.isNull():
        raise RoundError("the shape to round is empty or not a Part shape")
    if len(shape.Solids) != 1:
        raise RoundError("the shape to round must be one solid (it has %d)" % len(shape.Solids))
    try:
        radius = float(radius)
    except (TypeError, ValueError):
        raise RoundError("radius must be a number of millimetres, got %r" % (radius,)) from None
    if not radius > 0 or not math.isfinite(radius):
        raise RoundError("radius must be positive, got %g mm" % radius)
    if continuity not in CONTINUITIES:
        raise RoundError("continuity must be 'G1' or 'G2', got %r" % (continuity,))
    return radius


def check_edge_shape(link):
    """Dihedral angle and convexity along one edge."""
    first, last = link.edge.ParameterRange
    sides = link.sides()
    kinds = []
    for s in np.linspace(0.1, 0.9, 5):
        shape = sides.at(first + s * (last - first))
        angle = math.degrees(shape.angle)
        if angle > 178.0:
            raise RoundError("the faces meet tangentially there (%.1f degrees); there is no "
                             "sharp edge to round" % angle, link.name)
        if angle < 2.0:
            raise RoundError("the faces meet at %.1f degrees, too sharp to round" % angle,
                             link.name)
        kinds.append(shape.convex)
    if len(set(kinds)) != 1:
        raise RoundError("changes from convex to concave along its length; split it first",
                         link.name)


def _inside(domain, surf, point, uv):
    """True when ``point`` (the contact, whose parameters ``uv`` Newton found on the
    unbounded surface) lies on the trimmed face (``domain``: its FaceDomain).  On a
    plane those are the parameters already (the projection gives them back to
    round-off); other surfaces wrap them into the face's period or refine them."""
    u, v = (float(uv[0]), float(uv[1])) if surf.flat else surf.parameter(point, near=uv)
    return domain.contains(u, v)


def _beyond(point, face):
    """True when ``point`` lies outside the solid across ``face``'s surface."""
    surface = oriented(face)
    u, v = surface.parameter(point)
    return float((point - surface.value(u, v)).dot(surface.normal(u, v))) > 0.0


def _fits(edge, faces, radius, probes, spine=None, end_faces=(), domains=None):
    """True when the rolling ball of ``radius`` touches both faces inside them.

    A contact past one of ``end_faces`` (the faces that cut the blend at its ends)
    is not held to it: that part of the blend is cut off.  Near an end face meeting
    the edge obliquely (a pyramid's base) the section's contact leaves the face
    there before the cut does.

    Also where a face curves round the ball (a hole's wall, a convex cylinder
    seen from inside the material) the ball must be smaller than the face's
    radius of curvature there: the offset surface S - side r n stays regular
    while 1 + side r kappa > 0 for both principal curvatures kappa.

    domains : the faces' FaceDomain, when the caller asks again for other radii.
    """
    domains = domains or [FaceDomain(f) for f in faces]
    if spine is None or spine.radius != radius:
        spine = Spine(edge, faces[0], faces[1], radius)
    try:
        for t in probes:
            ball = spine.contact(t)
            for domain, surf, p, uv in ((domains[0], spine.s1, ball.p1, ball.uv1),
                                        (domains[1], spine.s2, ball.p2, ball.uv2)):
                if not _inside(domain, surf, p, uv) and \
                        not any(_beyond(p, end) for end in end_faces):
                    return False
                if not surf.flat and min(1.0 + spine.side * radius * k
                                           for k in surf.principal_curvatures(*uv)) < 1e-6:
                    return False
    except ContactFailure:
        return False
    return True


def crossing_fits(link, s_lo, s_hi):
    """True when the ball along a crossing (apex_plan.py: its curve bounds neither
    face) touches both faces inside them from section s_lo to s_hi."""
    probes = [link.t_of(s) for s in np.linspace(s_lo, s_hi, 9)]
    return _fits(link.edge, link.faces, link.spine.radius, probes, link.spine)


def radius_limit(link, radius, span=None, end_faces=()):
    """Raise RadiusTooLarge when the ball leaves the faces; bisect for the limit.

    span : (t0, t1), the part of the edge (curve parameters) the blend covers when
    it stops short of an end (at a corner patch); default the whole edge.
    end_faces : the faces the blend runs into at this edge's ends (see _fits).
    """
    a, b = link.edge.ParameterRange
    first, last = span if span is not None else (a, b)
    # keep off the edge's own ends (where an end face curving inwards, the rim of a
    # quarter cylinder, takes the contact off the face just at the vertex), not off a
    # corner section, where the blend really ends
    lo = 0.02 if abs(first - a) < 1e-12 * max(1.0, abs(a)) or span is None else 0.0
    hi = 0.02 if abs(last - b) < 1e-12 * max(1.0, abs(b)) or span is None else 0.0
    probes = first + (last - first) * np.linspace(lo, 1.0 - hi, 9)
    # the chain's own spine: its solved sections seed the blend's sampling later
    domains = [per_face("domain", f, FaceDomain) for f in link.faces]
    if _fits(link.edge, link.faces, radius, probes, link.spine, end_faces, domains):
        return
    lo, hi = 0.0, radius
    for _ in range(14):
        mid = 0.5 * (lo + hi)
        if _fits(link.edge, link.faces, mid, probes, None, end_faces, domains):
            lo = mid
        else:
            hi = mid
    raise RadiusTooLarge(link.name, radius, lo if lo > 0 else None)
