# SPDX-License-Identifier: GPL-3.0-or-later
"""Topological questions about the edges to round: their faces and end vertices.

Names follow FreeCAD's 1-based sub-element names ("Edge5", "Vertex3", "Face2").
"""

from dataclasses import dataclass
import math

import numpy as np
import Part

from .call_cache import per_shapes
from .errors import RoundError


def element_index(shape, sub, kind):
    """0-based index of sub-shape ``sub`` among ``shape``'s ``kind`` ('Edges', ...)."""
    for i, candidate in enumerate(getattr(shape, kind)):
        if candidate.isSame(sub):
            return i
    return None


class ElementIndex:
    """``element_index`` for many sub-shapes of one shape: the list read once and
    bucketed by hash code (isSame shapes share it; isSame decides within a bucket, so
    the answer is the first isSame element, as ``element_index`` finds it)."""

    def __init__(self, shape, kind):
        self.items = getattr(shape, kind)
        self.buckets = {}
        for i, item in enumerate(self.items):
            self.buckets.setdefault(item.hashCode(), []).append(i)

    def __call__(self, sub):
        for i in self.buckets.get(sub.hashCode(), ()):
            if self.items[i].isSame(sub):
                return i
        return None


def index_in(shape, sub, kind):
    """``element_index``, the shape's list indexed once per round_edges call (reading
    ``shape.Vertexes`` alone builds every vertex anew)."""
    return per_shapes("index " + kind, (shape,), lambda s: ElementIndex(s, kind))(sub)


def ancestors(shape, sub, kind):
    """``distinct(shape.ancestorsOfType(sub, kind))`` (kind: Part.Face, Part.Edge), asked
    once per round_edges call: OpenCASCADE maps the whole shape's ancestors on every
    call, and the chain, its ends and the corners ask the same vertices."""
    return list(per_shapes("ancestors " + kind.__name__, (shape, sub),
                           lambda a, b: distinct(a.ancestorsOfType(b, kind))))


def resolve_edges(shape, edges):
    """List of (name, Part.Edge) for ``edges`` given as names or Part.Edge objects."""
    out = []
    all_edges = shape.Edges
    for item in edges:
        if isinstance(item, str):
            name = item.strip()
            if not name.startswith("Edge") or not name[4:].isdigit():
                raise RoundError("'%s' is not an edge name such as 'Edge5'" % item)
            index = int(name[4:]) - 1
            if not 0 <= index < len(all_edges):
                raise RoundError("the shape has no %s (it has %d edges)" % (name, len(all_edges)),
                                 name)
            out.append((name, all_edges[index]))
        elif isinstance(item, Part.Edge):
            index = element_index(shape, item, "Edges")
            if index is None:
                raise RoundError("an edge given is not part of the shape")
            out.append(("Edge%d" % (index + 1), all_edges[index]))
        else:
            raise RoundError("edges must be Part.Edge objects or names like 'Edge5', got %r"
                             % (item,))
    seen = {}
    unique = []
    for name, edge in out:
        if name not in seen:
            seen[name] = True
            unique.append((name, edge))
    if not unique:
        raise RoundError("no edges to round")
    return unique


def distinct(shapes):
    out = []
    for s in shapes:
        if not any(s.isSame(o) for o in out):
            out.append(s)
    return out


def edge_faces(shape, name, edge):
    """The two distinct faces along ``edge``; RoundError otherwise."""
    faces = ancestors(shape, edge, Part.Face)
    if len(faces) == 1:
        raise RoundError("is the seam of a closed face; there is no edge to round there", name)
    if len(faces) != 2:
        raise RoundError("is shared by %d faces; only edges between two faces can be rounded"
                         % len(faces), name)
    return faces


@dataclass
class EdgeEnd:
    """One end of an open edge: its vertex and the third face meeting there.

    vertex : Part.Vertex; vertex_name : "VertexN"; face : Part.Face (the end face);
    param : edge curve parameter at the vertex.
    kind : "face" (the blend runs into the end face and is cut by it) or
        "corner" (the blend stops at ``s_cut``, its section through a corner ball,
        and a corner patch takes over: vertex_plan.py).
    """
    vertex: object
    vertex_name: str
    face: object
    param: float
    kind: str = "face"
    s_cut: float = None
    refusal: object = None      # RoundError to raise if the blend must end on ``face``
    beyond: bool = False        # a miter whose cut lies past the vertex (vertex_plan.py)


def edge_ends(shape, name, edge, faces, only=None, sides=None):
    """EdgeEnd for each end of an open ``edge`` between ``faces`` ([] for a closed edge).

    only : a Part.Vertex: the EdgeEnd at that end alone ([] if it is not one).
    sides : the edge_kind.EdgeSides of ``edge`` between ``faces`` when the caller has it.

    An end runs into its end face only where the vertex is trihedral: exactly
    three edges and three faces, the third face transverse to the edge.  At other
    vertices the end has no ``face`` and a ``refusal``, raised unless every edge
    there is rounded (an apex, apex_plan.py).
    """
    if edge.isClosed():
        return []
    ends = []
    for vertex in edge.Vertexes:
        if only is not None and not vertex.isSame(only):
            continue
        vname = "Vertex%d" % (index_in(shape, vertex, "Vertexes") + 1)
        vfaces = ancestors(shape, vertex, Part.Face)
        vedges = ancestors(shape, vertex, Part.Edge)
        others = [f for f in vfaces if not any(f.isSame(g) for g in faces)]
        param = edge.parameterAt(vertex)
        if len(vfaces) != 3 or len(vedges) != 3 or len(others) != 1:
            refusal = RoundError("%d faces and %d edges meet at this end of %s; an end runs "
                                 "into a face only where exactly three faces meet (round "
                                 "every edge here for a vertex blend)"
                                 % (len(vfaces), len(vedges), name), vname)
            ends.append(EdgeEnd(vertex, vname, None, param, refusal=refusal))
            continue
        end = EdgeEnd(vertex, vname, others[0], param)
        if sides is None:
            from .edge_kind import EdgeSides
            sides = EdgeSides(edge, faces[0], faces[1])
        at_vertex = {"t": param}         # the edge's point and tangent there, made once
        for k, face in enumerate(faces):
            if _reentrant(sides, k, vertex, vedges, at_vertex):
                index = element_index(shape, face, "Faces")
                # only an end the blend runs into its end face needs the face's corner
                end.refusal = RoundError(
                    "Face%d turns back round this end of %s (a re-entrant corner); round "
                    "the edges that meet here with it (a vertex blend) or end the blend "
                    "elsewhere" % (index + 1, name), vname)
        ends.append(end)
    return ends


def _direction_from(edge, vertex):
    """Unit tangent of ``edge`` at ``vertex``, pointing into the edge."""
    t = edge.parameterAt(vertex)
    first, last = edge.ParameterRange
    d = edge.tangentAt(t)
    v = np.array((d.x, d.y, d.z))
    v /= np.linalg.norm(v)
    return v if abs(t - first) <= abs(t - last) else -v


def _reentrant(sides, k, vertex, vedges, at_vertex):
    """True when face ``k`` of ``sides`` (EdgeSides)'s corner at ``vertex`` (between
    the edge and its other edge there) is wider than 180 degrees: its other edge turns
    away from the face's side.  at_vertex : {"t": the edge's parameter at the vertex},
    where the edge's point and unit tangent there are kept for the other face."""
    face, edge = sides.faces[k], sides.edge
    face_edges = face.Edges                 # each access builds the list anew
    others = [e for e in vedges if not e.isSame(edge) and any(e.isSame(f) for f in face_edges)]
    if len(others) != 1:
        return False
    t = at_vertex["t"]
    if "point" not in at_vertex:
        tangent = np.array(tuple(edge.tangentAt(t)))
        tangent /= np.linalg.norm(tangent)
        at_vertex["point"], at_vertex["tangent"] = np.array(tuple(edge.valueAt(t))), tangent
    point, tangent = at_vertex["point"], at_vertex["tangent"]
    # the vertex's parameters from the edge's curve on the face: exact, where a
    # projection onto a B-spline face costs about a millisecond
    inward, _ = sides.inward(k, point, tangent, t)
    return float(_direction_from(others[0], vertex).dot(inward)) < -1e-6


def tangent_continuations(shape, edge, vertex, tol_deg=1.0):
    """Edges other than ``edge`` at ``vertex`` that continue it tangentially."""
    out = []
    t0 = _tangent_at_vertex(edge, vertex)
    for other in ancestors(shape, vertex, Part.Edge):
        if other.isSame(edge):
            continue
        t1 = _tangent_at_vertex(other, vertex)
        if t0 is None or t1 is None:
            continue
        angle = math.degrees(math.acos(max(-1.0, min(1.0, abs(float(t0.dot(t1)))))))
        if angle < tol_deg:
            out.append(other)
    return out


def _tangent_at_vertex(edge, vertex):
    try:
        t = edge.parameterAt(vertex)
        d = edge.tangentAt(t)
    except Exception:
        return None
    v = np.array((d.x, d.y, d.z))
    n = np.linalg.norm(v)
    return v / n if n > 0 else None


def uv_of_vertex(face, vertex):
    """(u, v) of ``vertex`` on ``face``, from the curve on the face of an edge ending
    there (exact and cheap); projection when no edge has one."""
    for edge in face.Edges:
        if not any(v.isSame(vertex) for v in edge.Vertexes):
            continue
        try:
            found = face.curveOnSurface(edge)
        except Exception:
            found = None
        if found is not None:
            p = found[0].value(edge.parameterAt(vertex))
            return p.x, p.y
    return face.Surface.parameter(vertex.Point)
