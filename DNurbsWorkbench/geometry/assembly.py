# SPDX-License-Identifier: GPL-3.0-or-later
"""The rounded solid from the original faces and the blend faces, without booleans.

See brep_edit for why: the faces along each edge are split at the contact curves
(the split edges are the blends' own edges, so the shell closes without sewing),
the strips between edge and contact curves are dropped, each end face gets its
corner replaced by the blend's end curve.  Sewing is the fallback when an end
face had to be rebuilt with copied edges.
"""

import FreeCAD
import Part

from . import brep_edit, direct_trim
from .errors import RoundError
from .topology import element_index

SEWING_TOLERANCE = 1e-6      # mm; the faces meet within 1e-7 mm where they should


def check_overlaps(shape, blends, touch_points=()):
    """Refuse blends whose contact curves cross on a face they share.

    touch_points : (3,) points where contact curves may meet (a corner ball's
    contacts, where the curves of the blends around a corner end).
    """
    placed = []
    for b in blends:
        for edge, face, _ in b.contacts:
            for other, other_face, other_blend in placed:
                if other_blend is b or not face.isSame(other_face) or \
                        not _boxes_touch(edge, other, 1e-6):
                    continue
                dist, pairs, _ = edge.distToShape(other)
                if dist < 1e-6 and not all(
                        any((p - FreeCAD.Vector(*t)).Length < 1e-6 for t in touch_points)
                        for p, _ in pairs):
                    index = element_index(shape, face, "Faces")
                    raise RoundError("the blends of %s and %s overlap on Face%d; use a smaller "
                                     "radius" % (other_blend.name, b.name, index + 1))
            placed.append((edge, face, b))


def _boxes_touch(a, b, tol):
    """True unless the bounding boxes of ``a`` and ``b`` lie more than ``tol`` apart
    (distToShape costs a millisecond or more on long contact curves)."""
    box = a.BoundBox
    box.enlarge(tol)
    return box.intersect(b.BoundBox)


def explain_shared(shape, blends, error):
    """A clearer error when the failing blends share a face (they likely overlap)."""
    for i, a in enumerate(blends):
        for b in blends[i + 1:]:
            for _, fa, _ in a.contacts:
                if any(fa.isSame(fb) for _, fb, _ in b.contacts):
                    index = element_index(shape, fa, "Faces")
                    return RoundError("the blends of %s and %s overlap or touch on Face%d (%s); "
                                      "use a smaller radius" % (a.name, b.name, index + 1, error))
    return error


def assemble(shape, blends, corners=()):
    """One closed solid from ``shape``'s faces trimmed by the blends, the blend faces
    and the corner faces (CornerFace); pieces and corner faces are updated to the
    faces of the result when sewing copies them."""
    oriented = [(brep_edit.left_oriented(edge, face, keep), face)
                for b in blends for edge, face, keep in b.contacts]
    if direct_trim.applicable(blends, corners):
        solid = _assembled_directly(shape, blends, oriented)
        if solid is not None:
            return solid
    pairs = _splitting_pairs(oriented)
    try:
        return _assembled(shape, blends, corners, _split(shape, pairs))
    except RoundError as exc:
        if len({_face_key(f) for _, f in pairs}) < 2:
            raise
        first = exc
    # the splitter can drop pieces when several faces' splitting curves end at the same
    # points of one seam (the side chains of an L over its inner blend): split face by
    # face instead, on the shell of the splits before (the faces keep sharing their
    # edges), or else each face on its own (sewn afterwards)
    for split in (_split_on_shells, _split_face_by_face):
        try:
            return _assembled(shape, blends, corners, split(shape, pairs))
        except (RoundError, Part.OCCError, LookupError):
            continue
    raise first


def _assembled_directly(shape, blends, oriented):
    """The solid with the planar faces trimmed directly (direct_trim) and the others
    split by BRepFeat, or None (nothing changed) when that does not close up in the
    base's own shell.

    oriented : [(contact edge, face)], the kept side on each edge's left.
    """
    planar = [(e, f) for e, f in oriented if direct_trim.is_planar(f)]
    if not planar:
        return None
    pieces = [list(b.pieces) for b in blends]
    others = _splitting_pairs([(e, f) for e, f in oriented if not direct_trim.is_planar(f)])
    try:
        rounded = {link.edge.hashCode() for b in blends for link in b.chain.links}
        faces = _split_partly(shape, others, rounded) if others else list(shape.Faces)
        faces = direct_trim.trimmed_faces(faces, blends, planar)
        return _assembled(shape, blends, (), _splitter_order(shape, faces, oriented), sew=False)
    except (direct_trim.NotDirect, RoundError, Part.OCCError):
        for b, p in zip(blends, pieces):
            b.pieces = p
        return None


def _splitter_order(shape, faces, oriented):
    """``faces`` in the order the splitter lists them: the faces along the contact
    curves first, in the order of the faces of ``shape`` they were cut from, then
    the others.  The new faces go into the solid in this order, and a later pass
    takes the order of an edge's two faces for the sides of its blend (its v
    direction)."""
    index = {f.hashCode(): i for i, f in enumerate(shape.Faces)}
    origin = {e.hashCode(): index.get(f.hashCode(), len(index)) for e, f in oriented}

    def key(face):
        found = [origin[e.hashCode()] for e in face.Edges if e.hashCode() in origin]
        return (0, min(found)) if found else (1, 0)

    return sorted(faces, key=key)


def _split_partly(shape, pairs, rounded):
    """``_split`` when not every face is split.  The splitter returns the faces it
    reaches from the kept pieces, which need not be all: the others are added back
    as they were unless the split divided one of their edges (then their new
    version is among those returned, or the shell does not close and _reshaped
    says so).  rounded : hash codes of the rounded edges (the splitter may copy
    them into the strips it drops; the faces along them are trimmed anyway)."""
    faces = _split(shape, pairs)
    have = {f.hashCode() for f in faces} | {f.hashCode() for _, f in pairs}
    kept_edges = {e.hashCode() for f in faces for e in f.Edges}
    divided = {e.hashCode() for _, f in pairs for e in f.Edges} - kept_edges - rounded
    return faces + [f for f in shape.Faces if f.hashCode() not in have and
                    not any(e.hashCode() in divided for e in f.Edges)]


def _split(shape, pairs):
    """Faces of ``shape`` split by ``pairs`` (BRepFeat_SplitShape): the kept sides and
    everything connected to them."""
    left, connected = Part.makeSplitShape(shape, pairs)
    faces = []
    for f in list(connected) + list(left):
        if not any(f.isSame(g) for g in faces):
            faces.append(f)
    return faces


def _face_key(face):
    return face.hashCode()


def _by_face(pairs):
    groups = {}
    for edge, face in pairs:
        groups.setdefault(_face_key(face), (face, []))[1].append(edge)
    return list(groups.values())


def _split_on_shells(shape, pairs):
    """``_split`` one face's pairs at a time, each on the shell the previous split left
    (a face whose boundary a neighbour's split divided is looked up again)."""
    faces = list(shape.Faces)
    for face, edges in _by_face(pairs):
        shell = Part.Shell(faces)
        target = _face_holding(shell, face, edges[0])
        faces = _split(shell, [(e, target) for e in edges])
    return faces


def _face_holding(shell, face, edge):
    """The face of ``shell`` that is ``face`` or the piece of it that ``edge`` lies on."""
    for candidate in shell.Faces:
        if candidate.isSame(face):
            return candidate
    first = edge.Edges[0]                     # an edge or a wire of edges
    middle = first.valueAt(0.5 * (first.FirstParameter + first.LastParameter))
    key = _surface_key(face)
    for candidate in shell.Faces:
        if _surface_key(candidate) == key and \
                candidate.distToShape(Part.Vertex(middle))[0] < 1e-7:
            return candidate
    raise LookupError("the face split by a blend was lost")


def _split_face_by_face(shape, pairs):
    """``shape``'s faces with each face split on its own by its pairs (its kept pieces
    replace it).  Faces split this way no longer share the edges a neighbour's split
    divided, so the shell is sewn afterwards (_sewn)."""
    faces = list(shape.Faces)
    for face, edges in _by_face(pairs):
        left, _ = Part.makeSplitShape(face, [(e, face) for e in edges])
        pieces = []
        for f in left:
            if not any(f.isSame(g) for g in pieces):
                pieces.append(f)
        if not pieces:
            raise LookupError("a face split by a blend kept nothing")
        faces = [f for f in faces if not f.isSame(face)] + pieces
    return faces


def _assembled(shape, blends, corners, faces, sew=True):
    """The solid from the split ``faces`` (strips dropped, end faces rebuilt), the blend
    pieces and the corner faces; RoundError when they do not close up in ``shape``'s
    own shell and ``sew`` is false."""
    # hash codes identify a shape as isSame does (TShape and location): sets instead
    # of a pairwise isSame for every edge of every face
    chain_edges = {link.edge.hashCode() for b in blends for link in b.chain.links}
    kept = []
    for f in faces:
        if any(e.hashCode() in chain_edges for e in f.Edges):
            continue                                # the strip between edge and contact curve
        corners_of_f = {v.hashCode() for v in f.Vertexes}
        joined = True
        for b in blends:
            for end, cut in b.cuts:
                if end.vertex.hashCode() in corners_of_f:
                    blend_cut = [e for p in b.pieces for e in p.Edges if e.isSame(cut.edge)][0]
                    if not joined:
                        brep_edit.join_vertices(f)      # its wire is walked again
                    try:
                        f, joined = brep_edit.replace_corner_unjoined(f, end.vertex, blend_cut)
                    except brep_edit.CornerMismatch as exc:
                        raise RoundError("cannot rebuild the end face (%s)" % exc,
                                         end.vertex_name) from None
                    corners_of_f = {v.hashCode() for v in f.Vertexes}
        if not joined and not sew:
            brep_edit.join_vertices(f)
        kept.append(f)
    faces = kept + [p for b in blends for p in b.pieces] + [c.face for c in corners]
    solid = _reshaped(shape, faces)
    if solid is None:
        if not sew:
            raise RoundError("the trimmed faces do not close up in the solid's shell")
        solid = _sewn_into(shape, faces, blends, corners) or \
            _made_solid(faces, blends, corners)
    # Part.Shell runs ShapeFix on the faces, which may copy them: find the blend and
    # corner faces in the result again so that validation measures the right seams
    built = [p for b in blends for p in b.pieces] + [c.face for c in corners]
    found = [_same_or_matching(solid, p) for p in built]
    if _inside_out(built[0], found[0]):
        solid.reverse()
    k = 0
    for b in blends:
        b.pieces, k = found[k:k + len(b.pieces)], k + len(b.pieces)
    for c in corners:
        c.face, k = found[k], k + 1
    return solid


def _reshaped(shape, faces):
    """``shape`` with its faces replaced by ``faces``, or None when they do not close up
    that way.

    BRepTools_ReShape (replaceShape) swaps faces inside the shape's own shell and
    solid, so no new shell is built: Part.Shell runs a BRepCheck of every face of the
    solid, and Part.Solid classifies it to orient it, which together cost more than
    OpenCASCADE's whole fillet of a box edge.  The solid is validated once afterwards
    (validation.py).  One removed face stands for all new faces (a face may be
    replaced by a compound of faces); the others are replaced by nothing.
    """
    if len(shape.Solids) != 1 or len(shape.Shells) != 1:
        return None
    old = shape.Faces
    old_keys = {f.hashCode() for f in old}
    new_keys = {f.hashCode() for f in faces}
    gone = [f for f in old if f.hashCode() not in new_keys]
    added = [f for f in faces if f.hashCode() not in old_keys]
    if not gone or not added:
        return None
    host = gone[0]
    try:
        result = shape.replaceShape([(host, Part.Compound(added))] +
                                    [(f, Part.Compound([])) for f in gone[1:]])
    except Part.OCCError:
        return None
    solids, shells = result.Solids, result.Shells
    if len(solids) != 1 or len(shells) != 1 or not shells[0].isClosed() or \
            len(shells[0].Faces) != len(faces):
        return None
    return solids[0]


def _sewn_into(shape, faces, blends, corners):
    """``shape`` with its shell replaced by ``faces`` sewn (the edges corner patches
    and joined contact curves bring of their own are merged), or None.

    Cheaper than a new shell and solid (_made_solid): Part.Shell sews with
    ShapeUpgrade's defaults and checks every face, and Part.Solid classifies the
    solid to orient it; together 7 ms on a cube corner, 2.4 ms for the sewing
    alone.  The solid is oriented afterwards (_inside_out) and validated once
    (validation.py)."""
    if len(shape.Solids) != 1 or len(shape.Shells) != 1:
        return None
    pieces = [list(b.pieces) for b in blends]
    patches = [c.face for c in corners]
    try:
        shell = _sewn(faces, blends, corners)
        result = shape.replaceShape([(shape.Shells[0], shell)])
    except (RoundError, Part.OCCError):
        result = None
    if result is not None and len(result.Solids) == 1 and len(result.Shells) == 1 and \
            result.Shells[0].isClosed() and len(result.Faces) == len(faces):
        return result.Solids[0]
    for b, p in zip(blends, pieces):
        b.pieces = p
    for c, f in zip(corners, patches):
        c.face = f
    return None


def _made_solid(faces, blends, corners):
    """The solid from a new shell of ``faces``, sewn when they do not close up as
    they are (an end face rebuilt with copied edges, corner patches with edges of
    their own)."""
    shell = Part.Shell(faces)
    if not shell.isClosed():
        shell = _sewn(faces, blends, corners)
    try:
        return Part.Solid(shell)
    except Part.OCCError as exc:
        raise RoundError("the rounded faces do not make a solid (%s)" % exc) from None


def _inside_out(built, found):
    """True when the solid came out reversed: its copy ``found`` of the face ``built``
    (oriented outward when it was made) points the other way.  Both lie on the same
    surface, so one parameter point compares them; the solid's volume would tell too
    but costs up to a second on high-degree corner patches."""
    u0, u1, v0, v1 = built.ParameterRange
    u, v = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
    return built.normalAt(u, v).dot(found.normalAt(u, v)) < 0


def _same_or_matching(shape, face):
    for candidate in shape.Faces:
        if candidate.isSame(face):
            return candidate
    return _matching_face(shape, face)


def _splitting_pairs(pairs):
    """(edge or wire, face) pairs for BRepFeat_SplitShape.

    Contact curves of blends that meet at a corner end at the same point but at
    vertices of their own; the splitter needs one path there, so the curves that
    touch on a face are joined into a wire (the wire's edges are copies sharing
    the vertex: the shell is sewn afterwards).  The wire runs the way its curves
    do, keeping the kept side on its left.
    """
    by_face = []
    for edge, face in pairs:
        for f, edges in by_face:
            if f.isSame(face):
                edges.append(edge)
                break
        else:
            by_face.append((face, [edge]))
    out = []
    for face, edges in by_face:
        for group in Part.sortEdges(edges) if len(edges) > 1 else [edges]:
            if len(group) == 1:
                out.append((group[0], face))
                continue
            wire = Part.Wire(group)
            out.append((wire if _runs_along(wire, edges) else wire.reversed(), face))
    return out


def _oriented_ends(edge):
    a, b = edge.valueAt(edge.FirstParameter), edge.valueAt(edge.LastParameter)
    return (b, a) if edge.Orientation == "Reversed" else (a, b)


def _runs_along(wire, edges):
    """True when ``wire`` is walked the way the oriented ``edges`` it was made of are
    (sorting the edges into a path may have turned it round)."""
    first = wire.OrderedEdges[0]
    middle = first.valueAt(0.5 * (first.FirstParameter + first.LastParameter))
    source = min(edges, key=lambda e: e.distToShape(Part.Vertex(middle))[0])
    a1, b1 = _oriented_ends(first)
    a2, b2 = _oriented_ends(source)
    return (b1 - a1).dot(b2 - a2) > 0


def _sewn(faces, blends, corners=()):
    """A closed shell from ``faces`` by sewing, when an end face had to be rebuilt with
    new edges (ShapeFix adds the curves on a non-planar end face by copying them) or
    corner patches were added (their edges are their own).  The blends' pieces and
    the corner faces are looked up again in the sewn shell."""
    sewn = Part.Compound(faces)
    sewn.sewShape(SEWING_TOLERANCE)
    shells = sewn.Shells
    if len(shells) != 1 or not shells[0].isClosed():
        raise RoundError("the rounded faces do not close up (the blends may overlap each "
                         "other or run off their faces)")
    shell = shells[0]
    # the shell's fingerprints once: Face.Surface copies a B-spline surface each time
    keyed = [(f, _surface_key(f)) for f in shell.Faces]
    for b in blends:
        b.pieces = [_matching_face(shell, p, keyed) for p in b.pieces]
    for c in corners:
        c.face = _matching_face(shell, c.face, keyed)
    return shell


def _surface_key(face):
    """Cheap fingerprint of a face's surface: type, and for B-splines the pole counts
    and two poles (sewing and ShapeFix copy faces but keep their surfaces)."""
    surface = face.Surface
    if not hasattr(surface, "NbUPoles"):
        return (surface.TypeId,)
    first = surface.getPole(1, 1)
    last = surface.getPole(surface.NbUPoles, surface.NbVPoles)
    return (surface.TypeId, surface.NbUPoles, surface.NbVPoles,
            round(first.x, 7), round(first.y, 7), round(first.z, 7),
            round(last.x, 7), round(last.y, 7), round(last.z, 7))


def _matching_face(shell, face, keyed=None):
    """The face of ``shell`` that is ``face`` after sewing: the same B-spline surface,
    and where several faces share it (pieces of one blend) the same area and centre.
    keyed : [(face of ``shell``, its _surface_key)] when already computed."""
    key = _surface_key(face)
    if keyed is None:
        keyed = [(c, _surface_key(c)) for c in shell.Faces]
    candidates = [c for c, k in keyed if k == key]
    if len(candidates) == 1:
        return candidates[0]
    area, centre = face.Area, face.CenterOfMass
    for candidate in candidates or shell.Faces:
        if abs(candidate.Area - area) <= 1e-9 * max(1.0, area) and \
                (candidate.CenterOfMass - centre).Length <= 1e-7:
            return candidate
    raise RoundError("a blend face was lost while sewing the rounded faces")
