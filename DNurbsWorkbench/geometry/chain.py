# SPDX-License-Identifier: GPL-3.0-or-later
"""Tangent-continuous chains of edges, rounded as one blend (as Part Fillet does).

A selected edge is extended at each end by the edge that continues it
tangentially, until the chain closes or ends at a vertex where it turns.  The
chain is parametrized by s, its arc length; link i covers [s_i, s_{i+1}].

Faces are matched side by side along the chain (side 1 of the next link is the
face tangent to side 1 of this one at the joint).  Where a side's face changes at
a joint, the two faces meet along a seam through the joint's contact point that
lies in the section plane (other configurations are refused when the patches are
joined); the blend's cross direction runs along that seam, where tangent faces
have the same normal curvature, so the G2 data are continuous across the joint.
What does jump there is the faces' curvature *along* the chain (a line running
into an arc): the blend faces meet each other G1 at the joints.
"""

from dataclasses import dataclass

import numpy as np

from .edge_kind import EdgeSides
from .errors import RoundError
from .call_cache import oriented
from .section import section_ends
from .spine import Spine
from .topology import (edge_ends, edge_faces, index_in, tangent_continuations,
                       uv_of_vertex)


@dataclass
class Link:
    """One edge of a chain, walked from ``start`` to the other end vertex.

    reversed : the walk runs against the edge curve's parameter.
    faces : [face on side 1, face on side 2]; s0, s1 : global arc-length range.
    """
    name: str
    edge: object
    reversed: bool
    faces: list
    s0: float = 0.0
    s1: float = 0.0
    spine: object = None
    _sides: object = None

    def sides(self):
        """EdgeSides of the edge between ``faces`` (made on first use: the checks, the
        ends and the spine all ask the edge's shape)."""
        if self._sides is None:
            self._sides = EdgeSides(self.edge, self.faces[0], self.faces[1])
        return self._sides

    def t_of(self, s):
        a, b = self.edge.ParameterRange
        frac = (s - self.s0) / (self.s1 - self.s0)
        return b - frac * (b - a) if self.reversed else a + frac * (b - a)

    def speed(self):
        """d t / d s."""
        a, b = self.edge.ParameterRange
        return (b - a) / (self.s1 - self.s0)


@dataclass
class Chain:
    """span : (s_lo, s_hi) for a blend built only to continue its corners from (a
    crossing of no length at an apex, apex_plan.py): it gets no face."""
    links: list
    closed: bool
    ends: list          # [EdgeEnd at s = 0, EdgeEnd at s = length] (open chains)
    span: tuple = None

    @property
    def length(self):
        return self.links[-1].s1

    @property
    def name(self):
        return self.links[0].name

    def joints(self):
        """Global parameters of the joints between consecutive links (closed: incl. 0)."""
        out = [link.s0 for link in self.links[1:]]
        return ([0.0] + out) if self.closed and len(self.links) > 1 else out


def _normal_at(face, vertex):
    u, v = uv_of_vertex(face, vertex)
    n = face.normalAt(u, v)
    return np.array((n.x, n.y, n.z))


def _walk_vertex(edge, reversed_):
    """(start vertex, end vertex) of ``edge`` walked forward or reversed."""
    vertexes, start = edge.Vertexes, edge.ParameterRange[0]
    first = min(vertexes, key=lambda v: abs(edge.parameterAt(v) - start))
    last = [v for v in vertexes if not v.isSame(first)] or [first]
    return (last[0], first) if reversed_ else (first, last[0])


def _orient_next(edge, vertex):
    """True when ``edge`` must be walked reversed to start at ``vertex``."""
    return abs(edge.parameterAt(vertex) - edge.ParameterRange[1]) < \
        abs(edge.parameterAt(vertex) - edge.ParameterRange[0])


def _match_sides(previous_faces, faces, vertex):
    """``faces`` ordered to continue ``previous_faces`` side by side at ``vertex``."""
    out = []
    for old in previous_faces:
        n_old = _normal_at(old, vertex)
        best = max(faces, key=lambda f: (f.isSame(old), float(n_old.dot(_normal_at(f, vertex)))))
        out.append(best)
    if out[0].isSame(out[1]):
        raise RoundError("the faces along the tangent chain cannot be matched side by side")
    return out


def build_chain(shape, name, edge, names_by_index):
    """The Chain through the selected edge ``edge`` (name ``name``).

    names_by_index : {edge index: name} of all selected edges, used for messages.
    Returns the Chain; its links cover the selected edge and every edge reached by
    tangent continuation.
    """
    faces = edge_faces(shape, name, edge)
    first = Link(name, edge, False, faces)
    links = [first]
    closed = edge.isClosed()
    if not closed:
        for direction in (1, -1):
            while True:
                tip = links[-1] if direction == 1 else links[0]
                start, end = _walk_vertex(tip.edge, tip.reversed)
                vertex = end if direction == 1 else start
                nexts = tangent_continuations(shape, tip.edge, vertex)
                nexts = [e for e in nexts if not any(e.isSame(l.edge) for l in links)]
                if not nexts:
                    if direction == 1 and any(l.edge.isSame(links[0].edge) for l in links[1:]):
                        break
                    # did we come back to the first link?
                    if direction == 1 and len(links) > 1 and \
                            _walk_vertex(links[0].edge, links[0].reversed)[0].isSame(vertex):
                        closed = True
                    break
                if len(nexts) > 1:
                    raise RoundError("the tangent chain through %s branches here" % name,
                                     "Vertex%d" % (index_in(shape, vertex, "Vertexes") + 1))
                nxt = nexts[0]
                index = index_in(shape, nxt, "Edges")
                nname = names_by_index.get(index, "Edge%d" % (index + 1))
                nfaces = edge_faces(shape, nname, nxt)
                rev = _orient_next(nxt, vertex)
                if direction == -1:
                    rev = not rev            # walking backwards: the link must end at vertex
                link = Link(nname, nxt, rev, _match_sides(tip.faces, nfaces, vertex))
                if direction == 1:
                    links.append(link)
                else:
                    links.insert(0, link)
            if closed:
                break
    s = 0.0
    for link in links:
        link.s0, link.s1 = s, s + link.edge.Length
        s = link.s1
    ends = []
    if not closed:
        start = _walk_vertex(links[0].edge, links[0].reversed)[0]
        stop = _walk_vertex(links[-1].edge, links[-1].reversed)[1]
        for link, vertex in ((links[0], start), (links[-1], stop)):
            ends += edge_ends(shape, link.name, link.edge, link.faces, vertex, link.sides())
        if len(ends) != 2:
            raise RoundError("cannot find both ends of the chain", name)
    return Chain(links, closed, ends)


class ChainSource:
    """Section data along a chain for ``build_patch``.

    section(s) -> SectionEnds; sides(s) -> (surface 1, surface 2, curvature 1,
    curvature 2) for checking.  ``link`` (index) picks the link at a joint.
    ``ball_offset``: the G2 rows match the faces' normal curvature across plus this
    (1/mm; -side / r is the rolling ball's, for an apex's G1 blends, round_edges).
    """

    def __init__(self, chain, radius, fullness, continuity):
        self.chain = chain
        self.radius = float(radius)
        self.fullness = fullness
        self.continuity = continuity
        for link in chain.links:
            if link.spine is None:          # a crossing's spine comes made (apex_plan.py)
                sides = link.sides()
                link.spine = Spine(link.edge, link.faces[0], link.faces[1], radius, link.name,
                                   sides=sides)
                link.surfaces = list(sides.surfaces)
            else:
                link.surfaces = [oriented(f) for f in link.faces]
        sides = {link.spine.side for link in chain.links}
        if len(sides) != 1:
            raise RoundError("the tangent chain through %s changes from convex to concave"
                             % chain.name, chain.name)
        self.side = sides.pop()
        self.ball_offset = 0.0
        self._cache = {}
        self._curvatures = {}

    def hold_g2_rows(self, ball_offset=0.0):
        """Make the sections hold G2 rows (to the faces' curvature plus ``ball_offset``)
        in a G1 rounding: an apex's or a skewed corner's blends (round_edges).  The
        sections already made for the G1 rows are dropped."""
        self.continuity = "G2"
        self.ball_offset = ball_offset
        self._cache.clear()
        self._curvatures.clear()

    def link_index(self, s, prefer=None):
        links = self.chain.links
        if prefer is not None:
            return prefer
        for i, link in enumerate(links):
            if s <= link.s1 or i == len(links) - 1:
                return i
        return len(links) - 1

    def curvatures(self, s, link):
        """The normal-curvature functions (uv, point, direction) -> kappa of both faces
        of link ``link`` (made once per link: sampling and checking ask at every s)."""
        found = self._curvatures.get(link)
        if found is None:
            found = self._curvatures[link] = tuple(
                _face_curvature(surface, self.ball_offset)
                for surface in self.chain.links[link].surfaces)
        return found

    def section(self, s, link=None):
        i = self.link_index(s, link)
        key = (i, s)
        if key not in self._cache:
            lk = self.chain.links[i]
            ball = lk.spine.contact(lk.t_of(s))
            c1, c2 = self.curvatures(s, i)
            self._cache[key] = section_ends(ball, c1, c2, self.radius, self.side,
                                            self.fullness)
        return self._cache[key]

    def sides(self, s, link=None):
        i = self.link_index(s, link)
        c1, c2 = self.curvatures(s, i)
        surfaces = self.chain.links[i].surfaces
        return surfaces[0], surfaces[1], c1, c2


def _face_curvature(surface, offset=0.0):
    def curvature(uv, point, direction):
        return surface.normal_curvature(uv[0], uv[1], direction) + offset
    return curvature
