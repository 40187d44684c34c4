# SPDX-License-Identifier: GPL-3.0-or-later
"""Corner faces: the corner patch of every ``corner`` vertex as a Part face.

For a vertex where three blends of one kind meet (vertex_plan.py), the blend
whose end section runs between faces A and B bounds the corner patch at v = 0,
the one between C and A at v = 1, the one between B and C at u = 1; the patch
collapses to the ball's contact with A at u = 0 (corner_patch.py).  A is a
planar face when there is one: there the collapsed corner is curvature
continuous too.
"""

from dataclasses import dataclass

import numpy as np
import Part

from .corner_patch import BlendEnd, CornerFailure, CornerPatch
from .errors import RoundError
from .vec3 import cross, norm, vec


# reparametrization degrees tried, in turn, at a skewed G2 corner
SKEWED_POLY_DEGREES = (3, 4, 5)


@dataclass
class CornerFace:
    """The face built for one vertex meeting, and the patch behind it."""
    meeting: object
    patch: object
    face: object


def _is_plane(face):
    return type(face.Surface).__name__ == "Plane"


def _role_order(meeting, blends, widest=False):
    """Face indices (a, b, c) and the blend end on each pair of faces.

    A is a planar face when there is one; with ``widest`` the one of those where the
    patch's corner is widest (an apex's skewed corners: collapsing a corner of
    some 130 degrees leaves the patch far rounder than collapsing one of 60)."""
    faces = meeting.faces
    pairs = {}
    for e in meeting.ends:
        link = blends[e.index].chain.links[0 if e.which == 0 else -1]
        ks = tuple(sorted(k for k, f in enumerate(faces)
                          if f.isSame(link.faces[0]) or f.isSame(link.faces[1])))
        if len(ks) != 2:
            raise RoundError("the faces around the corner cannot be matched to its edges",
                             meeting.name)
        pairs[ks] = e
    planes = [k for k, f in enumerate(faces) if _is_plane(f)]
    a = planes[0] if planes else 0
    if widest:
        a = max(planes or range(3), key=lambda k: _corner_angle(meeting, blends, pairs, k))
    b, c = [k for k in range(3) if k != a]
    return a, b, c, pairs


def _corner_angle(meeting, blends, pairs, k):
    """Angle (radians) of the corner patch at its contact with face k, between the two
    end sections leaving that point."""
    point = meeting.ball.points[k]
    leaving = []
    for key, e in pairs.items():
        if k in key:
            d = _blend_end(blends[e.index], e.which, point).data([0.0])["Sp"][0]
            leaving.append(d / norm(d))
    return float(np.arccos(np.clip(leaving[0].dot(leaving[1]), -1.0, 1.0)))


def _blend_end(blend, which, start):
    surface = blend.surface
    end = blend.chain.ends[which]
    inner = tuple(k for k in surface.getVKnots() if 1e-12 < k < 1.0 - 1e-12)
    return BlendEnd(surface, end.s_cut, 1.0 if which == 1 else -1.0, np.asarray(start), inner)


def build_corner(meeting, blends, continuity, tension):
    """CornerFace for a ``corner`` meeting whose blends are built; RoundError if the
    corner cannot be filled."""
    # G1 corners between blends with G2 rows (an apex's, round_edges) are shaped by
    # their energy and collapse at their widest corner
    shaped = continuity == "G1" and all(getattr(blends[e.index], "rows", None) == "G2"
                                        for e in meeting.ends)
    skew = meeting.skew if continuity == "G2" else None
    a, b, c, pairs = _role_order(meeting, blends, widest=shaped)
    if skew is not None:
        # planned with the blends' flat ends (flat_ends.py); shaped too, as the least-norm
        # reparametrizations of a skewed corner fold or bend it sharply
        a = meeting.collapse
        b, c = [k for k in range(3) if k != a]
        shaped = True
    ball = meeting.ball
    c_a, c_b = ball.points[a], ball.points[b]
    key = lambda i, j: tuple(sorted((i, j)))
    e_ab, e_ca, e_bc = pairs[key(a, b)], pairs[key(c, a)], pairs[key(b, c)]
    ab = _blend_end(blends[e_ab.index], e_ab.which, c_a)
    ca = _blend_end(blends[e_ca.index], e_ca.which, c_a)
    bc = _blend_end(blends[e_bc.index], e_bc.which, c_b)
    for end, p in ((ab, ball.points[b]), (ca, ball.points[c]), (bc, ball.points[c])):
        if norm(end.end - p) > 1e-7:
            raise RoundError("the blends' end sections do not meet at the corner ball's "
                             "contacts (%.2g mm)" % norm(end.end - p), meeting.name)
    normal = ball.normals[a]
    plane = (c_a, normal) if _is_plane(meeting.faces[a]) else None
    # cubic reparametrizations first (every square corner), higher degrees only where
    # a skewed corner's cubics fold
    degrees = SKEWED_POLY_DEGREES if skew is not None else (None,)
    for degree in degrees:
        patch = CornerPatch(ab, ca, bc, continuity, normal, plane, tension, shaped, degree)
        try:
            surface = patch.build()
            break
        except CornerFailure as exc:
            failure = exc
    else:
        if skew is not None:
            raise RoundError("the corner cannot be filled in G2 (%s with reparametrizations of "
                             "degree up to %d; its end sections meet at %.1f, %.1f and %.1f "
                             "degrees)"
                             % ((failure, degrees[-1]) + tuple(skew)), meeting.name) from None
        raise RoundError("the corner cannot be filled (%s)" % failure, meeting.name) from None
    face = Part.Face(surface)
    # outward: at c_B the patch's normal is face B's outward normal
    u, v = 0.95, 0.05
    du = vec(surface.getDN(u, v, 1, 0))
    dv = vec(surface.getDN(u, v, 0, 1))
    if cross(du, dv).dot(ball.normals[b]) < 0:
        face.reverse()
    return CornerFace(meeting, patch, face)
