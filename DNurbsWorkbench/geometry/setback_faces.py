# SPDX-License-Identifier: GPL-3.0-or-later
"""Setbacks at corner vertices: where the blends stop, and the corner's faces.

``apply_setback`` moves each blend end of a corner d further back from the vertex
(after vertex_plan.cut_ends put it at the corner ball) and refuses what the
setback corner cannot do: vertices other than three planar faces with three
rounded edges of one kind, and setbacks that leave too little of an edge.
``build_setback`` makes the two patches (setback_corner.py) and the face curves
that split faces A, B and C.
"""

from dataclasses import dataclass, field
import math

import Part

from .corner_faces import _role_order
from .corner_patch import BlendEnd
from .errors import RoundError
from .setback_corner import SetbackCorner, SetbackFace, SetbackFailure
from .topology import element_index
from .vec3 import cross, norm, vec


def check_setback(setback):
    """The setback as a float (mm); RoundError when it is not a number >= 0."""
    try:
        value = float(setback)
    except (TypeError, ValueError):
        raise RoundError("setback must be a length in mm, got %r" % (setback,)) from None
    if not math.isfinite(value) or value < 0:
        raise RoundError("setback must be zero or a positive length in mm, got %r" % (setback,))
    return value


def _is_plane(face):
    return type(face.Surface).__name__ == "Plane"


def refuse_unless_corner(meeting):
    """RoundError unless ``meeting`` is a corner a setback can be built at."""
    if meeting.kind != "corner" or len(meeting.faces) != 3 or \
            not all(_is_plane(f) for f in meeting.faces):
        raise RoundError("setbacks need three planar faces at %s, each pair meeting at a "
                         "rounded edge of one kind (here: %s)" % (meeting.name, _what(meeting)),
                         meeting.name)


def _what(meeting):
    planar = sum(_is_plane(f) for f in meeting.faces)
    kinds = {"corner": "a corner", "miter": "a miter (a sharp edge)", "sequence":
             "convex and concave edges", "apex": "%d faces" % len(meeting.faces)}
    text = kinds.get(meeting.kind, meeting.kind)
    if meeting.kind == "corner":
        text += " with %d planar face(s) of 3" % planar
    return text


def apply_setback(meeting, chains, setback):
    """Move the corner ends of ``meeting`` back by ``setback`` along their chains."""
    refuse_unless_corner(meeting)
    for e in meeting.ends:
        chain = chains[e.index]
        end = chain.ends[e.which]
        link = chain.links[0] if e.which == 0 else chain.links[-1]
        other = chain.ends[1 - e.which]
        # the blend keeps at least a radius of length (shorter ones are ill-conditioned
        # to relax), shared with the other end when that is set back too
        far = getattr(other, "s_ball", other.s_cut) if other.kind == "corner" and \
            other.s_cut is not None else (chain.length if e.which == 0 else 0.0)
        room = abs(far - end.s_cut) - link.spine.radius
        if other.kind == "corner":
            room *= 0.5
        if setback >= room:
            raise RoundError("setback %.4g mm is longer than the blend of %s allows (about "
                             "%.3g mm)" % (setback, link.name, max(room, 0.0)), meeting.name)
        end.s_ball = end.s_cut
        end.s_cut = end.s_cut + setback if e.which == 0 else end.s_cut - setback


@dataclass
class SetbackBuilt:
    faces: list                         # two SetbackFace
    cuts: list = field(default_factory=list)    # (Part.Edge, face, keep (3,))
    points: list = field(default_factory=list)  # the hexagon's corners


def _end_of(blends, e, face):
    """BlendEnd of chain end ``e`` starting at its section's point on ``face``."""
    blend = blends[e.index]
    surface = blend.surface
    s = blend.chain.ends[e.which].s_cut
    inner = tuple(k for k in surface.getVKnots() if 1e-12 < k < 1.0 - 1e-12)
    points = [vec(surface.value(s, w)) for w in (0.0, 1.0)]
    start = min(points, key=lambda p: face.distToShape(Part.Vertex(*p))[0])
    return BlendEnd(surface, s, 1.0 if e.which == 1 else -1.0, start, inner)


def build_setback(solid, meeting, blends, continuity, tension):
    """SetbackBuilt for a corner ``meeting`` of ``solid`` whose blends end at their
    setbacks."""
    a, b, c, pairs = _role_order(meeting, blends)
    faces = meeting.faces
    key = lambda i, j: tuple(sorted((i, j)))
    ab = _end_of(blends, pairs[key(a, b)], faces[a])
    bc = _end_of(blends, pairs[key(b, c)], faces[b])
    ca = _end_of(blends, pairs[key(c, a)], faces[a])
    planes = {}
    for label, k in (("A", a), ("B", b), ("C", c)):
        n = meeting.ball.normals[k]
        planes[label] = (vec(faces[k].Surface.Position), n / norm(n))
    corner = SetbackCorner(ab, bc, ca, planes, continuity, tension)
    try:
        surfaces = corner.build()
    except SetbackFailure as exc:
        raise RoundError("the setback corner cannot be filled (%s)" % exc, meeting.name) from None
    for surface in surfaces:
        if _folds(surface, meeting.ball.centre):
            e = meeting.ends[0]
            end = blends[e.index].chain.ends[e.which]
            setback, radius = abs(end.s_cut - end.s_ball), meeting.ball.radius
            raise RoundError("the setback corner would fold or dent inwards past the corner "
                             "ball with a setback of %.4g mm (radius %.4g mm); try a %s one"
                             % (setback, radius, "smaller" if setback > 0.5 * radius
                                else "larger"), meeting.name)
    built = []
    for k, surface in enumerate(surfaces):
        face = Part.Face(surface)
        u, v = (0.05, 0.05) if k == 0 else (0.95, 0.05)
        du = vec(surface.getDN(u, v, 1, 0))
        dv = vec(surface.getDN(u, v, 0, 1))
        outward = meeting.ball.normals[a] if k == 0 else meeting.ball.normals[c]
        if cross(du, dv).dot(outward) < 0:
            face.reverse()
        built.append(SetbackFace(meeting, corner, face))
    vertex = vec(meeting.vertex.Point)
    cuts = []
    for surface, u, k, label in ((surfaces[0], 0.0, a, "A"), (surfaces[0], 1.0, b, "B"),
                                 (surfaces[1], 1.0, c, "C")):
        curve = surface.uIso(u)
        edge = curve.toShape()
        _inside(faces[k], edge, "Face%d" % (element_index(solid, faces[k], "Faces") + 1),
                meeting)
        mid = 0.5 * (edge.FirstParameter + edge.LastParameter)
        tangent = vec(edge.tangentAt(mid))
        keep = cross(planes[label][1], tangent)
        if keep.dot(vec(edge.valueAt(mid)) - vertex) < 0:
            keep = -keep
        cuts.append((edge, faces[k], keep))
    points = [corner.a1, corner.b1, corner.b2, corner.c1, corner.c2, corner.a2]
    return SetbackBuilt(built, cuts, points)


def _folds(surface, centre, count=12):
    """True when the patch's tangent plane passes the corner ball's centre somewhere.

    A corner wraps round its ball: every tangent plane keeps the centre on one side
    (at the face curves and sections by r).  A patch that folds (its normal turns
    over) or dents in deeper than that fails this; so do skewed corners with long
    setbacks (a prism's at setbacks above the radius), which are refused."""
    signs = []
    for i in range(count + 1):
        for j in range(count + 1):
            u, v = (i + 0.5) / (count + 1), (j + 0.5) / (count + 1)
            n = cross(vec(surface.getDN(u, v, 1, 0)), vec(surface.getDN(u, v, 0, 1)))
            signs.append(float(n.dot(vec(surface.value(u, v)) - centre)))
    return not (min(signs) > 0 or max(signs) < 0)


def _inside(face, edge, name, meeting, count=32):
    """RoundError when the face curve leaves its face, or turns more than it must (a
    wave or a loop: its tangent sweeps more than the angle between its end tangents)."""
    a, b = edge.ParameterRange
    tangents = []
    for k in range(count + 1):
        t = a + (b - a) * k / count
        if 0 < k < count and not face.isInside(edge.valueAt(t), 1e-7, True):
            raise RoundError("the setback's face curve leaves %s; use a smaller setback"
                             % name, meeting.name)
        d = vec(edge.tangentAt(t))
        tangents.append(d / norm(d))
    turned = sum(math.acos(max(-1.0, min(1.0, float(p.dot(q)))))
                 for p, q in zip(tangents[:-1], tangents[1:]))
    net = math.acos(max(-1.0, min(1.0, float(tangents[0].dot(tangents[-1])))))
    if turned > net + math.radians(5.0):
        raise RoundError("the setback's face curve on %s would wave or loop (it turns %.0f "
                         "degrees for %.0f)" % (name, math.degrees(turned), math.degrees(net)),
                         meeting.name)


def setback_corners(solid, meetings, blends, continuity, tension):
    """(corner faces, touch points) of every corner of a pass with a setback; the face
    curves join the contact curves that split faces A, B and C."""
    faces, points = [], []
    for meeting in meetings:
        built = build_setback(solid, meeting, blends, continuity, tension)
        blends[meeting.ends[0].index].contacts.extend(built.cuts)
        faces += built.faces
        points += built.points
    return faces, points
