# SPDX-License-Identifier: GPL-3.0-or-later
"""Planar faces trimmed at the contact curves by rebuilding their wires.

BRepFeat_SplitShape (``Part.makeSplitShape``) is the dearest OpenCASCADE call
of the assembly: about half a millisecond per face along a box edge, 1.8 ms on
a cylinder's top plane, where it intersects the blend's boundary B-spline with
the face to classify the pieces.  Where the answer is known beforehand it is
not needed: on a planar face each rounded edge is replaced by the blend's own
contact edge, and the edges meeting it at its ends are shortened to the contact
curve's end points (new edges on the same curves, through the blend's own
vertices).  The face on the far side of such an edge, the end face, gets the
same edge split in two (the piece towards the corner is what ``replace_corner``
then swaps for the blend's end curve), exactly as the splitter would leave it.
A plane needs no curves on its surface, so the edges stay shared and the shell
closes without sewing.

Only the simple situation is handled: every contact curve on the face belongs
to a chain whose open ends lie on end faces, and it runs from a point of the
edge before its rounded edge to a point of the edge after it.  Anything else
(corners, miters, joined contact curves, curved faces) raises NotDirect and is
left to the splitter.
"""

import math

import Part

from .brep_edit import wire_end, wire_start

ON_EDGE = 1e-7          # mm; the contact curves end on the faces' edges this closely


_NOTHING = Part.Compound([])     # a replacement by nothing removes the edge


class NotDirect(Exception):
    """The face cannot be trimmed without the splitter."""


def is_planar(face):
    return type(face.Surface).__name__ == "Plane"


def applicable(blends, corners):
    """True when every blend is closed or ends on end faces at both ends (no
    corner faces, miters or corner sections)."""
    if corners:
        return False
    for b in blends:
        chain = b.chain
        if not chain.closed and (len(b.cuts) != 2 or
                                 any(end.kind != "face" for end in chain.ends)):
            return False
    return True


def trimmed_faces(faces, blends, pairs):
    """``faces`` with each planar face in ``pairs`` trimmed at its contact curves
    and the edges they end on split where they do (in every face holding them).

    faces : the solid's faces (or those the splitter left); pairs : [(contact edge
    oriented with the kept side on its left, face)], only planar faces.
    Returns the new list of faces; raises NotDirect.
    """
    chain_edges = {}
    for b in blends:
        for link in b.chain.links:
            chain_edges[link.edge.hashCode()] = link.edge
    by_face = {}
    for edge, face in pairs:
        face = _current(face, faces, chain_edges)
        by_face.setdefault(face.hashCode(), (face, []))[1].append(edge)
    cuts = {}                  # edge hash -> (edge, [(vertex, corner vertex, face hash)])
    swaps = {}                 # face hash -> [(rounded edge as in the wire, contact edge)]
    for key, (face, contacts) in by_face.items():
        swaps[key] = _runs(face, contacts, chain_edges, cuts)
    pieces = {k: _pieces(edge, marks) for k, (edge, marks) in cuts.items()}
    out = []
    for face in faces:
        key = face.hashCode()
        mapping = list(swaps.get(key, ()))
        for edge in face.Edges:
            split = pieces.get(edge.hashCode())
            if split is None:
                continue
            forward, kept, strips = split
            parts = [p for p, owner in strips if owner != key]
            parts.append(kept)
            mapping.append((forward, kept if len(parts) == 1 else Part.Compound(parts)))
        if not mapping:
            out.append(face)
            continue
        swaps.pop(key, None)
        new = face.replaceShape(mapping)
        if len(new.Wires) != len(face.Wires) or not all(w.isClosed() for w in new.Wires):
            raise NotDirect("a trimmed face's wire does not close")
        out.append(new)
    if swaps:
        raise NotDirect("a face to trim is not among the faces")
    return out


def _current(face, faces, chain_edges):
    """``face``, or its version among ``faces`` when the splitter divided one of its
    edges: the planar face on the same plane along the same rounded edge."""
    key = face.hashCode()
    if any(f.hashCode() == key for f in faces):
        return face
    along = {e.hashCode() for e in face.Edges} & set(chain_edges)
    plane = face.Surface
    found = [f for f in faces if is_planar(f) and
             any(e.hashCode() in along for e in f.Edges) and _same_plane(plane, f.Surface)]
    if len(found) != 1:
        raise NotDirect("a face to trim was lost in the split")
    return found[0]


def _same_plane(a, b, tol=1e-9):
    return abs(abs(a.Axis.dot(b.Axis)) - 1.0) < tol and \
        abs((b.Position - a.Position).dot(a.Axis)) < tol * max(1.0, a.Position.Length)


def _runs(face, contacts, chain_edges, cuts):
    """The (rounded edge, contact edge) swaps of ``face`` and, in ``cuts``, where
    the edges before and after each run of rounded edges are to be cut."""
    if not is_planar(face):
        raise NotDirect("not a planar face")
    key = face.hashCode()
    unused = list(contacts)
    swaps = []
    for wire in face.Wires:
        edges = wire.OrderedEdges
        count = len(edges)
        rounded = [e.hashCode() in chain_edges for e in edges]
        if all(rounded):
            swapped = _swapped(edges, unused)
            if not wire_end(swapped[-1][1]).isSame(
                    wire_start(swapped[0][1])):
                raise NotDirect("the contact curves of a closed chain do not close")
            swaps += swapped
            continue
        # walk the wire from a plain edge: runs of rounded edges between plain ones
        first = rounded.index(False)
        order = [(first + i) % count for i in range(1, count + 1)]
        run = []
        for i in order:
            if rounded[i]:
                run.append(i)
                continue
            if run:
                swapped = _swapped([edges[j] for j in run], unused)
                swaps += swapped
                before, after = edges[(run[0] - 1) % count], edges[i]
                start, end = wire_start(swapped[0][1]), wire_end(swapped[-1][1])
                if start.isSame(wire_start(before)):
                    swaps.append((before, _NOTHING))      # already split there (BRepFeat)
                else:
                    _mark(cuts, before, start, wire_end(before), key)
                if end.isSame(wire_end(after)):
                    swaps.append((after, _NOTHING))
                else:
                    _mark(cuts, after, end, wire_start(after), key)
                run = []
    if unused:
        raise NotDirect("a contact curve runs along no rounded edge of its face")
    return swaps


def _swapped(run, contacts):
    """[(rounded edge, its contact edge)] along a run of rounded edges, whose
    contact curves must join end to end."""
    swapped = [(e, _contact_of(e, contacts)) for e in run]
    for rounded, contact in swapped:
        if not _same_way(rounded, contact):
            raise NotDirect("a contact curve runs against its face's wire")
    for (_, c1), (_, c2) in zip(swapped[:-1], swapped[1:]):
        if not wire_end(c1).isSame(wire_start(c2)):
            raise NotDirect("the contact curves of a chain do not join")
    return swapped


def _contact_of(rounded, contacts):
    """The contact edge among ``contacts`` that runs along the edge ``rounded`` (the
    nearest to it at the contact's middle), taken out of the list.  A wrong pick
    does not join its neighbours or the edges around it (NotDirect)."""
    if not contacts:
        raise NotDirect("a rounded edge has no contact curve on its face")
    best = contacts[0] if len(contacts) == 1 else \
        min(contacts, key=lambda c: _off_edge(rounded, c))
    contacts.remove(best)
    return best


def _off_edge(edge, other):
    """Distance from ``other``'s middle to ``edge`` (its foot clamped to the edge)."""
    a, b = other.ParameterRange
    point = other.valueAt(0.5 * (a + b))
    first, last = edge.ParameterRange
    t = min(max(edge.Curve.parameter(point), first), last)
    return (edge.valueAt(t) - point).Length


def _same_way(rounded, contact):
    """True when the oriented edges ``rounded`` and ``contact`` (side by side on a
    face) run the same way at the contact's middle."""
    a, b = contact.ParameterRange
    t = 0.5 * (a + b)
    tangent = contact.tangentAt(t)
    if contact.Orientation == "Reversed":
        tangent = -tangent
    s = rounded.Curve.parameter(contact.valueAt(t))
    along = rounded.tangentAt(s)
    if rounded.Orientation == "Reversed":
        along = -along
    return tangent.dot(along) > 0


def _mark(cuts, edge, vertex, corner, face_key):
    """Record that ``edge`` is cut at ``vertex``, dropping its part towards
    ``corner``, by the contact curve on the face ``face_key``."""
    entry = cuts.setdefault(edge.hashCode(), (edge, []))
    entry[1].append((vertex, corner, face_key))


def _pieces(edge, marks):
    """(edge forward, kept piece, [(strip piece, face key)]) of ``edge`` cut at the
    marked vertices; the pieces run the edge's own way, on its own curve."""
    forward = edge if edge.Orientation != "Reversed" else edge.reversed()
    first_v, last_v = forward.firstVertex(), forward.lastVertex()
    if first_v.isSame(last_v):
        raise NotDirect("a closed edge meets a rounded one")
    curve = forward.Curve
    f, l = forward.ParameterRange
    lo, hi = (f, first_v), (l, last_v)
    strips = []
    for vertex, corner, face_key in marks:
        t = curve.parameter(vertex.Point)
        if curve.isPeriodic() and not f < t < l:
            period = curve.getPeriod() if hasattr(curve, "getPeriod") else curve.LastParameter - \
                curve.FirstParameter
            t += period * math.floor((l - t) / period)
        if not f < t < l or (curve.value(t) - vertex.Point).Length > ON_EDGE:
            raise NotDirect("a contact curve does not end on the edge it meets")
        if corner.isSame(first_v):
            if t <= lo[0]:
                raise NotDirect("two cuts of one edge overlap")
            strips.append(((f, first_v), (t, vertex), face_key))
            lo = (t, vertex)
        elif corner.isSame(last_v):
            if t >= hi[0]:
                raise NotDirect("two cuts of one edge overlap")
            strips.append(((t, vertex), (l, last_v), face_key))
            hi = (t, vertex)
        else:
            raise NotDirect("the rounded edge does not end where the cut edge does")
    if not lo[0] < hi[0]:
        raise NotDirect("the cuts of an edge cross")
    kept = _segment(curve, lo, hi)
    return forward, kept, [(_segment(curve, a, b), key) for a, b, key in strips]


def _segment(curve, start, end):
    """The edge on ``curve`` between (parameter, vertex) ``start`` and ``end``, with
    those very vertices."""
    (a, va), (b, vb) = start, end
    piece = curve.toShape(a, b)
    return piece.replaceShape([(piece.firstVertex(), _oriented(va, "Forward")),
                               (piece.lastVertex(), _oriented(vb, "Reversed"))])


def _oriented(vertex, orientation):
    """``vertex`` (the same vertex) with the given orientation: a replacement takes
    the orientation it is given."""
    return vertex if vertex.Orientation == orientation else vertex.reversed()
