# SPDX-License-Identifier: GPL-3.0-or-later
"""What happens where rounded edges meet at a vertex (vertex blends, issue 6).

Every open chain has two ends.  An end whose vertex no other selected chain
reaches runs into its end face (issue 5).  Where chains meet, the vertex must
have as many faces as edges; it is handled by kind:

* ``corner``: all three edges rounded and of one kind (all convex or all
  concave).  The three blends stop at their sections through the ball that
  touches the three faces (corner_ball.py) and a corner patch fills the
  triangle between them (corner_patch.py).
* ``miter``: two edges of one kind rounded, the third sharp: the blends run on
  and cut each other (miter.py).  With a sharp edge of the same kind (the top
  edges of a box) the cut lies before the vertex; with one of the other kind
  (the outer front edges of an L bracket meeting its sharp inner edge, a block's
  base edges meeting its sharp vertical edges) it lies past the vertex.
* ``sequence``: all three edges rounded, of mixed kinds.  The edge whose kind
  differs from the other two is rounded first; its blend ends on the face the
  other two share, which turns them into one tangent chain running over the
  blend's end, rounded next (round_edges.py).
* ``apex``: four or more faces, every edge rounded and all of one kind: split
  into corners joined by blends between faces that share only the vertex
  (apex_plan.py).  A vertex of four or more faces with an edge left sharp is
  refused (an end can run into a face only where three faces meet).
* anything else is refused with a message naming the vertex.
"""

from dataclasses import dataclass, field

import Part

from .corner_ball import corner_ball, section_through
from .edge_kind import edge_shape
from .errors import RoundError
from .oriented_surface import OrientedSurface
from .topology import ElementIndex, distinct, element_index
from .vec3 import norm, vec


@dataclass
class ChainEnd:
    """End ``which`` (0: s = 0, 1: s = length) of chain ``index``."""
    index: int
    which: int


@dataclass
class VertexMeeting:
    """Selected chain ends that meet at one vertex."""
    vertex: object
    name: str
    ends: list = field(default_factory=list)
    kind: str = ""
    faces: list = field(default_factory=list)       # the three faces at the vertex
    ball: object = None
    convex: bool = True
    minority: int = None                            # chain index rounded first (sequence)
    collapse: int = None                            # G2 skewed corner: face the patch collapses at
    skew: list = None                               # and its end sections' angles (flat_ends.py)


def _end_link(chain, which):
    return chain.links[0] if which == 0 else chain.links[-1]


def meetings(shape, chains):
    """[VertexMeeting] for every vertex reached by two or more selected chain ends.

    Raises RoundError where chains meet other than end to end (a chain's inner
    joint touched by another chain) or where the vertex is not trihedral.
    """
    vertex_key = ElementIndex(shape, "Vertexes")     # asked for every end and vertex
    found = {}
    for i, chain in enumerate(chains):
        for which, end in enumerate(chain.ends):
            key = vertex_key(end.vertex)
            meeting = found.setdefault(key, VertexMeeting(end.vertex, end.vertex_name))
            meeting.ends.append(ChainEnd(i, which))
    touching = {}
    for i, chain in enumerate(chains):
        for link in chain.links:
            for vertex in link.edge.Vertexes:
                key = vertex_key(vertex)
                is_end = key in found and any(e.index == i for e in found[key].ends)
                touching.setdefault(key, {})[i] = (is_end, vertex, link.name)
    for key, by_chain in touching.items():
        if len(by_chain) > 1 and not all(is_end for is_end, _, _ in by_chain.values()):
            (i, (_, vertex, a)), (j, (_, _, b)) = list(by_chain.items())[:2]
            name = "Vertex%d" % (key + 1)
            raise RoundError("the selected edges %s and %s meet here, where one of them runs "
                             "on tangentially; only edges that end here can be blended "
                             "together" % (a, b), name)
    for m in found.values():
        end = chains[m.ends[0].index].ends[m.ends[0].which]
        if len(m.ends) == 1 and end.refusal is not None and end.face is None:
            raise end.refusal
    out = [m for m in found.values() if len(m.ends) >= 2]
    for m in out:
        faces = distinct(shape.ancestorsOfType(m.vertex, Part.Face))
        edges = distinct(shape.ancestorsOfType(m.vertex, Part.Edge))
        if len(faces) < 3 or len(edges) != len(faces):
            raise RoundError("%d edges and %d faces meet here; rounded edges can meet only "
                             "where as many faces as edges meet" % (len(edges), len(faces)),
                             m.name)
        if len(faces) > 3 and len(m.ends) != len(edges):
            selected = [_end_link(chains[e.index], e.which).edge for e in m.ends]
            missing = ["Edge%d" % (element_index(shape, e, "Edges") + 1) for e in edges
                       if not any(e.isSame(s) for s in selected)]
            raise RoundError("%d faces meet here and %d of its %d edges are rounded; a vertex "
                             "where more than three faces meet is rounded only with all its "
                             "edges (select %s too)" % (len(faces), len(m.ends), len(edges),
                                                        ", ".join(missing)), m.name)
        if len({e.index for e in m.ends}) != len(m.ends):
            raise RoundError("both ends of the chain through %s meet here; round it together "
                             "with another edge or split it" % chains[m.ends[0].index].name,
                             m.name)
        m.faces = faces
    return out


def _edge_convex(shape, edge, vertex):
    faces = distinct(shape.ancestorsOfType(edge, Part.Face))
    t = edge.parameterAt(vertex)
    a, b = edge.ParameterRange
    t = t + (1e-3 if abs(t - a) < abs(t - b) else -1e-3) * (b - a)
    return edge_shape(edge, faces[0], faces[1], t).convex


def classify(shape, chains, meeting):
    """Set ``meeting.kind`` (and ``convex`` / ``minority``) or raise RoundError."""
    vertex = meeting.vertex
    selected = [_end_link(chains[e.index], e.which).edge for e in meeting.ends]
    edges = distinct(shape.ancestorsOfType(vertex, Part.Edge))
    names = [chains[e.index].name for e in meeting.ends]
    kinds = [_end_link(chains[e.index], e.which).spine.side > 0 for e in meeting.ends]
    if len(meeting.faces) > 3:
        if len(set(kinds)) != 1:
            raise RoundError("%d rounded edges meet here, convex (%s) and concave (%s); a "
                             "vertex where more than three faces meet is rounded only with "
                             "edges of one kind" % (
                                 len(kinds), ", ".join(n for n, k in zip(names, kinds) if k),
                                 ", ".join(n for n, k in zip(names, kinds) if not k)),
                             meeting.name)
        meeting.kind = "apex"
        meeting.convex = kinds[0]
        return
    if len(meeting.ends) == 2:
        other = [e for e in edges if not any(e.isSame(s) for s in selected)][0]
        index = element_index(shape, other, "Edges")
        if kinds[0] == kinds[1]:
            meeting.kind = "miter"
            meeting.convex = kinds[0]
            links = [_end_link(chains[e.index], e.which) for e in meeting.ends]
            meeting.face_t = [f for f in links[0].faces
                              if any(f.isSame(g) for g in links[1].faces)][0]
            beyond = kinds[0] != _edge_convex(shape, other, vertex)
            for e in meeting.ends:
                chains[e.index].ends[e.which].kind = "miter"
                chains[e.index].ends[e.which].beyond = beyond
            return
        kind = ["concave", "convex"]
        raise RoundError("the selected edges %s (%s) and %s (%s) meet here with Edge%d, which "
                         "is not selected: a convex and a concave blend cannot end against "
                         "each other at a sharp edge; select Edge%d too (rounded in passes)"
                         % (names[0], kind[kinds[0]], names[1], kind[kinds[1]], index + 1,
                            index + 1), meeting.name)
    if len(set(kinds)) == 1:
        meeting.kind = "corner"
        meeting.convex = kinds[0]
        return
    odd = [e for e, k in zip(meeting.ends, kinds) if kinds.count(k) == 1][0]
    meeting.kind = "sequence"
    meeting.minority = odd.index


def setup_corner(meeting, chains, radius):
    if meeting.kind != "corner" or meeting.ball is not None:
        return                  # an apex's corners come with their balls (apex_plan.py)
    _setup_corner(meeting, chains, radius)


def _setup_corner(meeting, chains, radius):
    """Find the corner ball and cut each chain end at its section through the ball.

    Sets ``meeting.ball`` (faces ordered as ``meeting.faces``) and, on each chain
    end, kind "corner" and ``s_cut``.
    """
    side = 1.0 if meeting.convex else -1.0
    surfaces = [OrientedSurface(f) for f in meeting.faces]
    guesses = corner_guesses(meeting, chains)
    try:
        meeting.ball = corner_ball(surfaces, radius, side, guesses)
    except ArithmeticError as exc:
        raise RoundError("the corner cannot be rounded (%s)" % exc, meeting.name) from None
    cut_ends(meeting, chains)


def corner_guesses(meeting, chains):
    """(u, v) on each of ``meeting.faces`` near the vertex to start a corner ball from:
    the vertex's projection, bettered by the contacts of the chains' balls there."""
    point = vec(meeting.vertex.Point)
    guesses = [OrientedSurface(f).parameter(point) for f in meeting.faces]
    for e in meeting.ends:
        chain = chains[e.index]
        link = _end_link(chain, e.which)
        try:
            ball = link.spine.contact(chain.ends[e.which].param)
        except ArithmeticError:
            continue
        for k, f in enumerate(meeting.faces):
            if f.isSame(link.faces[0]):
                guesses[k] = tuple(ball.uv1)
            elif f.isSame(link.faces[1]):
                guesses[k] = tuple(ball.uv2)
    return guesses


def cut_ends(meeting, chains, overlap_check=True):
    """Cut each chain end of a corner at its section through ``meeting.ball``: kind
    "corner" and ``s_cut`` on the end (a crossing's end comes with its guess there).
    ``overlap_check``: refuse chains whose two corner sections cross (an apex's
    crossings may have no length: apex_plan checks them)."""
    for e in meeting.ends:
        chain = chains[e.index]
        link = _end_link(chain, e.which)
        end = chain.ends[e.which]
        s_vertex = 0.0 if e.which == 0 else chain.length
        if end.s_cut is not None:
            s_vertex = end.s_cut
        try:
            s_cut = section_through(link, meeting.ball.centre, s_vertex)
        except ArithmeticError as exc:
            raise RoundError(str(exc), meeting.name) from None
        if not link.s0 < s_cut < link.s1:
            raise RoundError("the corner blend needs more of %s than its length; use a smaller "
                             "radius" % link.name, meeting.name)
        ball = link.spine.contact(link.t_of(s_cut))
        if norm(ball.center - meeting.ball.centre) > 1e-7:
            raise RoundError("the rolling ball of %s does not reach the corner ball" % link.name,
                             meeting.name)
        end.kind, end.s_cut = "corner", float(s_cut)
    for chain in {e.index for e in meeting.ends} if overlap_check else ():
        c = chains[chain]
        if not c.closed and c.ends[0].s_cut is not None and c.ends[1].s_cut is not None \
                and c.ends[0].s_cut >= c.ends[1].s_cut:
            raise RoundError("the corner blends at both ends of %s overlap; use a smaller radius"
                             % c.name, meeting.name)
