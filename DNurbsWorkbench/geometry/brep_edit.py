# SPDX-License-Identifier: GPL-3.0-or-later
"""Editing a solid's faces around a blend without booleans.

Booleans between a blend and the faces it is tangent to are a weak spot of
OpenCASCADE, so the rounded solid is assembled instead:

* faces along the edge are split at the contact curves with BRepFeat_SplitShape
  (``Part.makeSplitShape``), which keeps the topology shared: the contact edge
  in the split face is the very edge of the blend face;
* the face at each end of the edge gets its corner replaced by the blend's end
  curve (``replace_corner``), both for convex ends (the face shrinks) and for
  concave ones (it grows);
* the kept faces and the blend faces form one closed shell.

BRepFeat_SplitShape returns the faces on the *left* of each splitting edge (seen
from outside, walking along the edge) and everything connected to them, so
every splitting edge is first oriented to have the kept side on its left.
"""


from .vec3 import vec, cross



def uv_on_face(face, edge, t):
    """(u, v) of ``edge``'s point at parameter t on ``face``: from the edge's curve on
    the face when it has one (exact and cheap), else by projection."""
    return uv_reader(face, edge)(t)


def uv_reader(face, edge):
    """``uv_on_face(face, edge, t)`` as a function of t, the edge's curve on the face
    looked up once (each lookup builds a Python curve)."""
    on_face = face.curveOnSurface(edge)
    if on_face is not None:
        value = on_face[0].value

        def from_curve(t):
            point = value(t)
            return point.x, point.y
        return from_curve
    return lambda t: face.Surface.parameter(edge.valueAt(t))


def left_oriented(edge, face, keep):
    """``edge`` or its reverse, so that ``face``'s part on its left lies along ``keep``.

    keep : (3,) a direction, at the edge's middle, pointing into the part to keep.
    """
    t = 0.5 * (edge.FirstParameter + edge.LastParameter)
    tangent = vec(edge.tangentAt(t))
    if edge.Orientation == "Reversed":
        tangent = -tangent
    u, v = uv_on_face(face, edge, t)
    left = cross(vec(face.normalAt(u, v)), tangent)
    return edge if left.dot(keep) > 0 else edge.reversed()


def wire_start(edge):
    """First vertex of an oriented edge as a wire walks it (``Vertexes`` need not list
    an edge's vertices in order: a box's edges list some backwards)."""
    return edge.firstVertex(True)


def wire_end(edge):
    return edge.lastVertex(True)


def _coincide(v, w, tol=1e-7):
    return (v.Point - w.Point).Length <= tol


class CornerMismatch(RuntimeError):
    """The end curve does not meet the face's edges where they were split."""


def replace_corner(face, vertex, cut):
    """``face`` with the corner at ``vertex`` replaced by the edge ``cut``.

    In the face's wire through ``vertex`` the two edges meeting there, A -> vertex
    and vertex -> B, are replaced by ``cut`` running A -> B (``cut``'s end vertices
    must be A and B themselves, i.e. shared with the neighbouring faces).
    """
    new, joined = replace_corner_unjoined(face, vertex, cut)
    if not joined:
        join_vertices(new)
    return new


def join_vertices(face):
    """Join coincident vertices of ``face``'s wires in place (ShapeFix)."""
    face.fix(1e-7, 1e-9, 1e-5)


def replace_corner_unjoined(face, vertex, cut):
    """(face, joined): ``replace_corner`` that leaves a planar face's wire with the
    coincident vertices of a ``cut`` not shared with the split edges (joined False)
    to a sewing that follows, which joins them as ShapeFix would (at 1.5 ms a face);
    join_vertices before editing that face again."""
    for wire in face.Wires:
        if any(v.isSame(vertex) for v in wire.Vertexes):
            break
    else:
        raise CornerMismatch("vertex not on the face")
    edges = wire.OrderedEdges
    count = len(edges)
    incoming = [i for i in range(count) if wire_end(edges[i]).isSame(vertex)]
    if len(incoming) != 1:
        raise CornerMismatch("vertex is not a simple corner of the face")
    k = incoming[0]
    e_in, e_out = edges[k], edges[(k + 1) % count]
    a, b = wire_start(e_in), wire_end(e_out)
    shared = True
    if wire_start(cut).isSame(a) and wire_end(cut).isSame(b):
        oriented = cut
    elif wire_start(cut).isSame(b) and wire_end(cut).isSame(a):
        oriented = cut.reversed()
    elif _coincide(wire_start(cut), a) and _coincide(wire_end(cut), b):
        oriented, shared = cut, False
    elif _coincide(wire_start(cut), b) and _coincide(wire_end(cut), a):
        oriented, shared = cut.reversed(), False
    else:
        raise CornerMismatch("end curve does not meet the split edges")
    new = face.replaceShape([(e_in, oriented)]).removeShape([e_out])
    if type(face.Surface).__name__ != "Plane":
        # the end curve has no curve on this surface yet (only a Geom plane needs none):
        # ShapeFix adds it by projection, on the shared edge itself (and joins the
        # coincident vertices where the split edges are copies)
        join_vertices(new)
        return new, True
    # the split edges may be copies (joined into a wire at a corner): then the end
    # curve meets them at coincident vertices of its own
    return new, shared
