# SPDX-License-Identifier: GPL-3.0-or-later
"""A vertex where four or more rounded edges of one kind meet (an apex), as corners.

apex_balls.py finds the n - 2 corner balls the ideal rolling-ball rounding has
there (a triangulation of the cycle of faces round the vertex).  This module
turns the apex into what the trihedral machinery already builds:

* one ``corner`` meeting per triangle: three faces, their ball, and the three
  chain ends that stop at its sections (corner_patch.py fills it);
* one *crossing* per diagonal (i, j): a chain along the curve where the surfaces
  of faces i and j (which share only the vertex) cross, rounded by the rolling
  ball touching both faces like any edge, from its section through one corner's
  ball to its section through the other's.  On planes it is the strip of a
  cylinder, as in the ideal rounding.

A crossing whose two balls are one (a regular pyramid: one ball touches every
face) has no length: its blend is built a little either side of that section,
only for the two corners to continue it, and gets no face; the two corner
patches meet each other along the section, G1 / G2 through that blend.
"""

import numpy as np
import FreeCAD

from .apex_balls import ApexBalls, diagonals
from .chain import Chain, Link
from .errors import RoundError
from .oriented_surface import OrientedSurface
from .round_checks import crossing_fits
from .spine import Spine
from .topology import EdgeEnd, element_index
from .vec3 import norm, vec
from .vertex_plan import ChainEnd, VertexMeeting, corner_guesses, cut_ends

ZERO_LENGTH = 1e-9      # mm, relative to max(1, r): corner balls this close are one
# mm: a crossing shorter than this but longer than zero would be a sliver face below
# the sewing tolerance (assembly.SEWING_TOLERANCE = 1e-6 mm)
MIN_LENGTH = 1e-5


class Crossing(Chain):
    """The chain of a diagonal: one link along the crossing curve, between the two
    faces (its ends are the two corners' sections)."""


def face_cycle(meeting, chains):
    """(faces, ends): the faces round the vertex in order and, for each i, the
    ChainEnd whose edge lies between faces i and i + 1 (mod n)."""
    pairs = [(e, _end_link(chains[e.index], e.which).faces) for e in meeting.ends]
    end, (first, second) = pairs[0]
    faces, ends, used = [first, second], [end], {0}
    while len(ends) < len(pairs):
        last = faces[-1]
        for k, (e, (a, b)) in enumerate(pairs):
            if k in used or not (a.isSame(last) or b.isSame(last)):
                continue
            faces.append(b if a.isSame(last) else a)
            ends.append(e)
            used.add(k)
            break
        else:
            raise RoundError("the faces round the vertex do not form one cycle", meeting.name)
    if not faces[-1].isSame(faces[0]):
        raise RoundError("the faces round the vertex do not form one cycle", meeting.name)
    return faces[:-1], ends


def _end_link(chain, which):
    return chain.links[0] if which == 0 else chain.links[-1]


def _face_name(shape, face):
    return "Face%d" % (element_index(shape, face, "Faces") + 1)


def _crossing_curve(shape, face_a, face_b, point):
    """(curve, t) where the surfaces of the two faces cross through ``point``."""
    p = vec(point)
    try:
        curves = face_a.Surface.intersectSS(face_b.Surface)
    except Exception:                            # OCCT raises its own types here
        curves = []
    best, best_t, best_d = None, None, np.inf
    for curve in curves:
        t = curve.parameter(point)
        d = norm(vec(curve.value(t)) - p)
        if d < best_d:
            best, best_t, best_d = curve, t, d
    if best is None or best_d > 1e-7:
        raise ArithmeticError("the surfaces of %s and %s do not cross through the vertex"
                              % (_face_name(shape, face_a), _face_name(shape, face_b)))
    return best, best_t


def _s_of(link, t):
    """Chain parameter of edge parameter ``t`` (the inverse of Link.t_of)."""
    a, b = link.edge.ParameterRange
    frac = (b - t) / (b - a) if link.reversed else (t - a) / (b - a)
    return link.s0 + frac * (link.s1 - link.s0)


def _crossing(shape, meeting, faces, balls, radius, side):
    """Crossing between ``faces`` from the corner ball balls[0] to balls[1]."""
    vertex = meeting.vertex
    curve, t0 = _crossing_curve(shape, faces[0], faces[1], vertex.Point)
    tangent = vec(curve.tangent(t0)[0])
    speed = norm(vec(curve.getD1(t0)[1]))
    along = [float((b.centre - vec(vertex.Point)).dot(tangent)) for b in balls]
    half = (max(abs(a) for a in along) + 3.0 * radius + 1.0) / speed
    edge = curve.toShape(max(t0 - half, curve.FirstParameter),
                         min(t0 + half, curve.LastParameter))
    link = Link(meeting.name, edge, along[1] < along[0], list(faces))
    link.s0, link.s1 = 0.0, edge.Length
    link.spine = Spine(edge, faces[0], faces[1], radius, meeting.name, side=side)
    ends = []
    for ball in balls:
        t = curve.parameter(_point(ball.centre))
        ends.append(EdgeEnd(vertex, meeting.name, None, t, kind="corner", s_cut=_s_of(link, t)))
    return Crossing([link], False, ends)


def _third(triangle, i, j):
    return [k for k in triangle if k not in (i, j)][0]


def _corner_ahead(crossing, third_face, side):
    """True when the corner whose third face is ``third_face`` lies at growing s along
    the crossing: there the rolling ball would run into that face."""
    link = crossing.links[0]
    t = link.t_of(0.5 * (link.s0 + link.s1))
    origin, axis = link.spine.plane(t)
    towards = -axis if link.reversed else axis
    surface = OrientedSurface(third_face)
    normal = surface.normal(*surface.parameter(origin))
    return side * float(towards.dot(normal)) > 0.0


def _point(p):
    return FreeCAD.Vector(*(float(c) for c in p))


def split_apex(shape, meeting, chains, radius):
    """Corner meetings replacing the ``apex`` meeting; appends its crossings to ``chains``.

    Returns [VertexMeeting] (kind "corner", ball set, ends cut).  RoundError naming
    the vertex where the balls do not fit or a crossing cannot be built.  The
    corners are skewed; in G2 round_edges gives their blends flat ends
    (flat_ends.py).
    """
    faces, cycle_ends = face_cycle(meeting, chains)
    n = len(faces)
    side = 1.0 if meeting.convex else -1.0
    probe = VertexMeeting(meeting.vertex, meeting.name, meeting.ends, faces=faces)
    balls = ApexBalls([OrientedSurface(f) for f in faces], radius, side,
                      corner_guesses(probe, chains))
    try:
        corners = balls.arrangement()
    except ArithmeticError as exc:
        raise RoundError("the vertex cannot be rounded (%s)" % exc, meeting.name) from None
    crossing_of = {}
    for (i, j), (c0, c1) in diagonals(corners, n).items():
        pair = (corners[c0].ball, corners[c1].ball)
        try:
            crossing = _crossing(shape, meeting, (faces[i], faces[j]), pair, radius, side)
        except ArithmeticError as exc:
            raise RoundError("the vertex cannot be rounded (%s)" % exc, meeting.name) from None
        chains.append(crossing)
        ahead = [_corner_ahead(crossing, faces[_third(corners[c].faces, i, j)], side)
                 for c in (c0, c1)]
        if ahead[0] == ahead[1]:
            raise RoundError("the corners on both sides of the blend between %s and %s lie on "
                             "one side of it" % (_face_name(shape, faces[i]),
                                                 _face_name(shape, faces[j])), meeting.name)
        if ahead[0]:                # a crossing of no length: its direction was arbitrary
            crossing.ends.reverse()
        crossing_of[(i, j)] = (len(chains) - 1, {c0: int(ahead[0]), c1: int(ahead[1])})
    out = []
    for c, corner in enumerate(corners):
        i, j, k = corner.faces
        ends = []
        for a, b in ((i, j), (j, k), (i, k)):
            if (a, b) in crossing_of:
                index, which = crossing_of[(a, b)]
                ends.append(ChainEnd(index, which[c]))
            else:
                ends.append(cycle_ends[a] if (b - a) % n == 1 else cycle_ends[b])
        sub = VertexMeeting(meeting.vertex, meeting.name, ends, kind="corner",
                            faces=[faces[i], faces[j], faces[k]], ball=corner.ball,
                            convex=meeting.convex)
        cut_ends(sub, chains, overlap_check=False)
        out.append(sub)
    for index, _ in crossing_of.values():
        _check_length(chains[index], radius, meeting.name)
    for e in meeting.ends:
        chain = chains[e.index]
        if not chain.closed and chain.ends[0].s_cut is not None and \
                chain.ends[1].s_cut is not None and chain.ends[0].s_cut >= chain.ends[1].s_cut:
            raise RoundError("the corner blends at both ends of %s overlap; use a smaller radius"
                             % chain.name, meeting.name)
    return out


def _check_length(crossing, radius, name):
    """Give a crossing its span (a little past both corners: a crossing is often far
    shorter than its section is wide, and a blend that short is ill-conditioned to
    relax); refuse slivers and crossings whose ball leaves the faces."""
    lo, hi = (end.s_cut for end in crossing.ends)
    link = crossing.links[0]
    if abs(hi - lo) <= ZERO_LENGTH * max(1.0, radius):
        hi = lo = crossing.ends[1].s_cut = crossing.ends[0].s_cut
    crossing.span = (lo - 0.5 * radius, hi + 0.5 * radius)
    if hi == lo:
        return
    if hi < lo:
        raise RoundError("the corner balls here lie the wrong way round along the blend "
                         "between them", name)
    if hi - lo < MIN_LENGTH:
        raise RoundError("the corner balls here lie %.2g mm apart: nearly, but not exactly, one "
                         "ball touches all faces; the blend between them would be too small a "
                         "face" % abs(hi - lo), name)
    if not crossing_fits(link, lo, hi):
        raise RoundError("the ball rolling between %s's corners leaves the faces; use a smaller "
                         "radius" % name, name)
