# SPDX-License-Identifier: GPL-3.0-or-later
"""The rounded solid from the original faces and the blend faces, without booleans.

See brep_edit for why: the faces along each edge are split at the contact curves
(the split edges are the blends' own edges, so the shell closes without sewing),
the strips between edge and contact curves are dropped, each end face gets its
corner replaced by the blend's end curve.  Sewing is the fallback when an end
face had to be rebuilt with copied edges.
"""

import Part

from . import brep_edit
from .errors import RoundError
from .topology import element_index

SEWING_TOLERANCE = 1e-6      # mm; the faces meet within 1e-7 mm where they should


def check_overlaps(shape, blends):
    """Refuse blends whose contact curves cross on a face they share."""
    placed = []
    for b in blends:
        for edge, face, _ in b.contacts:
            for other, other_face, other_blend in placed:
                if other_blend is b or not face.isSame(other_face):
                    continue
                if edge.distToShape(other)[0] < 1e-6:
                    index = element_index(shape, face, "Faces")
                    raise RoundError("the blends of %s and %s overlap on Face%d; use a smaller "
                                     "radius" % (other_blend.name, b.name, index + 1))
            placed.append((edge, face, b))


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


def assemble(shape, blends):
    pairs = [(brep_edit.left_oriented(edge, face, keep), face)
             for b in blends for edge, face, keep in b.contacts]
    left, connected = Part.makeSplitShape(shape, pairs)
    faces = []
    for f in list(connected) + list(left):
        if not any(f.isSame(g) for g in faces):
            faces.append(f)
    chain_edges = [link.edge for b in blends for link in b.chain.links]
    kept = []
    for f in faces:
        if any(e.isSame(c) for c in chain_edges for e in f.Edges):
            continue                                # the strip between edge and contact curve
        for b in blends:
            for end, cut in b.cuts:
                if any(v.isSame(end.vertex) for v in f.Vertexes):
                    blend_cut = [e for p in b.pieces for e in p.Edges if e.isSame(cut.edge)][0]
                    try:
                        f = brep_edit.replace_corner(f, end.vertex, blend_cut)
                    except brep_edit.CornerMismatch as exc:
                        raise RoundError("cannot rebuild the end face (%s)" % exc,
                                         end.vertex_name) from None
        kept.append(f)
    faces = kept + [p for b in blends for p in b.pieces]
    shell = Part.Shell(faces)
    if not shell.isClosed():
        shell = _sewn(faces, blends)
    try:
        solid = Part.Solid(shell)
    except Part.OCCError as exc:
        raise RoundError("the rounded faces do not make a solid (%s)" % exc) from None
    if solid.Volume < 0:
        solid.reverse()
    return solid


def _sewn(faces, blends):
    """A closed shell from ``faces`` by sewing, when an end face had to be rebuilt with
    new edges (ShapeFix adds the curves on a non-planar end face by copying them).
    The blends' pieces are looked up again in the sewn shell."""
    sewn = Part.Compound(faces)
    sewn.sewShape(SEWING_TOLERANCE)
    shells = sewn.Shells
    if len(shells) != 1 or not shells[0].isClosed():
        raise RoundError("the rounded faces do not close up (the blends may overlap each "
                         "other or run off their faces)")
    shell = shells[0]
    for b in blends:
        b.pieces = [_matching_face(shell, p) for p in b.pieces]
    return shell


def _matching_face(shell, face):
    """The face of ``shell`` that is ``face`` after sewing (same area and centre)."""
    area, centre = face.Area, face.CenterOfMass
    for candidate in shell.Faces:
        if abs(candidate.Area - area) <= 1e-9 * max(1.0, area) and \
                (candidate.CenterOfMass - centre).Length <= 1e-7:
            return candidate
    raise RoundError("a blend face was lost while sewing the rounded faces")
