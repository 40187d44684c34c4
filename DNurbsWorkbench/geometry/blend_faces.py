# SPDX-License-Identifier: GPL-3.0-or-later
"""The blend of one chain: its surface (sampled, then relaxed) and its faces.

``build_surface`` samples the sections of every link adaptively, relaxes the
joined net with the solver (method "dnurbs") and checks the relaxed surface
half-way between the samples again.  ``build_faces`` cuts the blend at the ends
of an open chain by the end faces and at the joints between links, giving one
face per edge, and lists the contact edges with the faces they split.
"""

import math

import numpy as np
import FreeCAD
import Part

from . import brep_edit
from .blend_patch import (Tolerances, build_patch, join_patches, joined_basis, midpoint_errors,
                          orientation_flipped, surface_from_net)
from .contact import ContactFailure
from .dnurbs_blend import V_DEGREE, relax_blend
from .end_trim import EndCut
from .errors import RoundError
from .revolved import revolved_source
from .translated import translated_source


def _extension(blend):
    """Arc length by which to extend the blend beyond each open end of the chain
    (negative where it stops short of the end, at a corner patch's section)."""
    chain = blend.chain
    if chain.span is not None:
        return [-chain.span[0], chain.span[1] - chain.length]
    out = []
    for which, (end, link) in enumerate(zip(chain.ends, (chain.links[0], chain.links[-1]))):
        if end.kind == "corner":
            out.append(-end.s_cut if which == 0 else end.s_cut - chain.length)
            continue
        if end.refusal is not None and end.kind == "face":
            raise end.refusal
        spine = link.spine
        width = spine.radius * (1.0 + 1.0 / math.tan(0.5 * spine.shape.angle))
        _, axis = spine.plane(end.param)
        u, v = end.face.Surface.parameter(end.vertex.Point)
        n3 = np.array(tuple(end.face.normalAt(u, v)))
        tilt = math.acos(min(1.0, abs(float(n3.dot(axis)))))
        if tilt > math.radians(80):
            raise RoundError("the end face meets %s almost tangentially; the blend cannot be "
                             "ended there" % link.name, end.vertex_name)
        # the end cut reaches width * tan(tilt) past the vertex's section plane; a miter
        # cut past the vertex (sharp edge of the other kind) up to a width further
        out.append(width * ((1.3 if end.beyond else 0.3) + 1.2 * math.tan(tilt)))
    return out


def _pieces(chain, ext):
    """[(link index, s_lo, s_hi)] patches to build, end to end along the chain.

    Open chains run past their ends by ``ext`` (start, end): the edge curve and
    the faces' surfaces continue there by their own (polynomial) extrapolation,
    smoothly, so the fit is not spoiled near the ends.
    """
    links = chain.links
    out = [(i, link.s0, link.s1) for i, link in enumerate(links)]
    if not chain.closed:
        out[0] = (0, links[0].s0 - ext[0], out[0][2])
        out[-1] = (out[-1][0], out[-1][1], links[-1].s1 + ext[1])
    return out


def build_surface(blend, continuity, tol, shortcuts=True, method="dnurbs", shape=None):
    """Sample the sections adaptively, then (method "dnurbs") relax the joined net.

    The closed-form quintic sections decide where to sample; the D-NURBS net on
    those samples is checked half-way between them again and refined until the
    relaxed surface, too, meets the tolerances.
    """
    chain = blend.chain
    links = chain.links
    ext = [0.0, 0.0] if chain.closed else _extension(blend)
    if shortcuts:
        # one ball solve for the whole blend: a rim turned about its axis, a straight
        # edge between extrusions moved along it (probed over the extended range)
        turned = revolved_source(blend.source) or translated_source(blend.source, ext)
        if turned is not None:
            blend.source = turned
    periodic = chain.closed and len(links) == 1

    def patch_for(i, lo, hi, params=None):
        try:
            return build_patch(blend.source, i, lo, hi, periodic, continuity, tol, params=params)
        except ContactFailure as exc:
            raise RoundError("the rolling ball cannot follow the faces (%s)" % exc,
                             links[i].name) from None
        except ArithmeticError as exc:
            raise RoundError(str(exc), links[i].name) from None

    blend.patches = [patch_for(i, lo, hi) for i, lo, hi in _pieces(chain, ext)]
    # the sections on both sides of a joint agree to the faces' own precision: exactly
    # on analytic faces, within the blend tolerance where a face is an earlier blend
    same = max(1e-9, (tol or Tolerances()).gap)
    for left, right in zip(blend.patches[:-1], blend.patches[1:]):
        if np.abs(left.poles[-1] - right.poles[0]).max() > same:
            raise RoundError("the faces along the tangent chain change away from its joints; "
                             "such chains are not supported yet", blend.name)
    if method == "closed_form":
        if blend.flats:
            raise RoundError("a skewed corner at an end of this blend needs its end sections "
                             "flat to fourth order, which only the D-NURBS relaxation gives "
                             "(method 'dnurbs')", blend.name)
        blend.surface = join_patches(blend.patches)
        blend.flipped = blend.patches[0].flipped
        return
    tol = tol or Tolerances()
    for _ in range(4):
        joined = joined_basis(blend.patches, chain.closed and len(blend.patches) > 1)
        try:
            net, result = relax_blend(blend.patches, joined, continuity, shape, blend.vb,
                                      chain.closed, flats=blend.flats)
        except ArithmeticError as exc:
            raise RoundError(str(exc), blend.name) from None
        surface = surface_from_net(net, joined, blend.vb.occ, V_DEGREE)
        refined, worst = [], [0.0, 0.0, 0.0]
        for patch in blend.patches:
            bad = []
            for tm, errs in midpoint_errors(surface, patch, blend.source, continuity):
                worst = [max(w, e) for w, e in zip(worst, errs)]
                if errs[0] > tol.gap or errs[1] > tol.angle or errs[2] > tol.curvature:
                    bad.append(tm)
            refined.append(bad)
        if not any(refined):
            break
        blend.patches = [patch_for(p.link, p.range[0], p.range[1], list(p.params) + bad)
                         if bad else p for p, bad in zip(blend.patches, refined)]
    else:
        raise RoundError("the relaxed blend misses the tolerances (gap %.2g mm, angle %.2g rad, "
                         "r*dk %.2g)" % tuple(worst), blend.name)
    blend.surface = surface
    blend.net = net
    blend.relax = {"steps": result["steps"], "residual": result["residual"],
                   "gap": worst[0], "angle": worst[1], "r_dk": worst[2]}
    blend.flipped = orientation_flipped(surface, blend.patches[0])


def _split_pieces(blend, face, keeps, extra_cuts):
    """``face`` split at the end cuts ((EndCut, keep (3,)) in ``keeps``), the extra
    cuts and the chain's joints: the pieces to keep."""
    chain = blend.chain
    pairs = [(brep_edit.left_oriented(cut.edge, face, keep), face) for cut, keep in keeps]
    for edge, keep in extra_cuts:
        pairs.append((brep_edit.left_oriented(edge, face, keep), face))
    # an end face or a miter cuts the blend at an open end; a corner section does not
    cut = [True, True] if chain.closed else [end.kind != "corner" for end in chain.ends]
    joint_pairs, first = _joint_pairs(blend, face, cut[0], cut[1])
    pairs += joint_pairs
    if not pairs:
        return [face]
    left, connected = Part.makeSplitShape(face, pairs)
    pieces = []
    for f in list(connected) + list(left):
        if not any(f.isSame(g) for g in pieces):
            pieces.append(f)
    if first is not None:
        pieces = list(Part.makeSplitShape(face, [first])[0][:1]) + pieces
    return pieces


def _natural_face(blend, surface, extra_cuts):
    """The blend's one face as the natural face of its surface cut down to the end
    cuts, or None.  Where every end cut is an isoline (end faces square to the spine:
    box edges, wedges) splitting the face along the cuts (BRepFeat, the dearest
    OpenCASCADE call of a rounding) gives the same face as segmenting the surface;
    the cuts' edges become the natural face's boundary edges."""
    chain = blend.chain
    if extra_cuts or chain.closed or len(chain.links) != 1 or not blend.cuts:
        return None
    u0, u1 = surface.bounds()[:2]
    limits = [u0, u1]
    for end, cut in blend.cuts:
        t = cut.isoline()
        if t is None:
            return None
        limits[0 if end is chain.ends[0] else 1] = t
    if not limits[0] < limits[1]:
        return None
    piece = surface.copy()
    piece.segment(limits[0], limits[1], 0.0, 1.0)
    face = Part.Face(piece)
    if blend.flipped:
        face.reverse()
    edges = face.Edges
    for end, cut in blend.cuts:
        t = limits[0 if end is chain.ends[0] else 1]
        cut.edge = _nearest_isoline_edge(face, edges, t)
    return face


def _nearest_isoline_edge(face, edges, t):
    """The first of ``edges`` of ``face`` lying nearest the isoline u = t: least
    ``_off_isoline``, as min() picks it; an edge's samples stop once one is off by more
    than the best edge's (its distance can then only be larger)."""
    best, best_off = None, None
    for edge in edges:
        off = _off_isoline(face, edge, t, best_off)
        if off is not None and (best_off is None or off < best_off):
            best, best_off = edge, off
    return best


def _off_isoline(face, edge, t, beyond=None):
    """How far ``edge`` of ``face`` lies from the isoline u = t (parameter units), the
    largest at three samples; None as soon as one exceeds ``beyond``."""
    first, last = edge.ParameterRange
    worst = None
    uv_at = brep_edit.uv_reader(face, edge)
    for s in (first, 0.5 * (first + last), last):
        off = abs(uv_at(s)[0] - t)
        worst = off if worst is None else max(worst, off)
        if beyond is not None and worst > beyond:
            return None
    return worst


def _isoline_edge(surface, u):
    line = Part.Geom2d.Line2dSegment(FreeCAD.Base.Vector2d(u, 0.0), FreeCAD.Base.Vector2d(u, 1.0))
    return line.toShape(surface, 0.0, 1.0)


def _joint_pairs(blend, face, cut_at_start, cut_at_end):
    """(isoline edge, face) pairs cutting the blend at the chain's joints.

    The splitter returns the pieces on the left of its edges (brep_edit), so every
    piece must lie left of one: the end cuts keep the first and the last piece, and
    each joint keeps the piece after it.  Where the blend starts at a corner section
    (no cut there) but is cut at its other end, each joint keeps the piece before it
    instead.  Where neither end is cut (a chain between two corner patches) the
    joints keep the pieces after them and ``first``, the first joint turned round,
    splits off the first piece on its own (the splitter takes no edge twice).

    Returns (pairs, first or None).
    """
    chain, surface = blend.chain, blend.surface
    out, first = [], None
    backward = not (cut_at_start or chain.closed) and cut_at_end
    joints = [link.s0 for link in chain.links[1:]]
    for k, s_joint in enumerate(joints):
        edge = _isoline_edge(surface, s_joint)
        s_u = np.array(tuple(surface.getDN(s_joint, 0.5, 1, 0)))
        out.append((brep_edit.left_oriented(edge, face, -s_u if backward else s_u), face))
        if k == 0 and not (cut_at_start or cut_at_end or chain.closed):
            first = (brep_edit.left_oriented(edge, face, -s_u), face)
    return out, first


def _between_corners(blend):
    """The part of a blend built past its corner sections (Chain.span) that runs
    between them, None when they coincide.  The segment keeps the parametrization,
    so its boundaries are the corners' sections exactly."""
    lo, hi = (end.s_cut for end in blend.chain.ends)
    if not hi > lo:
        return None
    surface = blend.surface.copy()
    surface.segment(lo, hi, 0.0, 1.0)
    return surface


def _whole_face(blend, surface):
    face = Part.Face(surface)
    if blend.flipped:
        face.reverse()
    return face


def _keeps(surface, ends):
    """[(EndCut, keep (3,))] for the cuts at the chain's ends [(EndCut, s_end)]: the
    blend's direction along it at the cut, pointing into the part to keep."""
    keeps = []
    for cut, s_end in ends:
        t_cut = 0.5 * (cut.t0 + cut.t1)
        s_u = np.array(tuple(surface.getDN(t_cut, 0.5, 1, 0)))
        keeps.append((cut, s_u if s_end == 0.0 else -s_u))
    return keeps


def build_faces(blend, extra_cuts=()):
    """Trim the blend at the chain ends, cut it at the joints: one face per link.

    extra_cuts : [(Part.Edge, keep (3,))] cuts made elsewhere (a miter with another
    blend), ``keep`` pointing into the part to keep.
    """
    chain, surface = blend.chain, blend.surface
    if chain.span is not None:
        surface = _between_corners(blend)
        if surface is None:
            return              # built only for the corners to continue (no face)
    ends = []
    for end, s_end in zip(chain.ends, (0.0, chain.length)):
        if end.kind != "face":
            continue                  # a corner section (natural boundary) or a miter
        t_guess = s_end
        try:
            cut = EndCut(surface, end.face, t_guess)
        except ArithmeticError as exc:
            raise RoundError("the blend cannot be cut by the end face (%s)" % exc,
                             end.vertex_name) from None
        blend.cuts.append((end, cut))
        ends.append((cut, s_end))
    natural = _natural_face(blend, surface, extra_cuts)
    pieces = [natural] if natural is not None else \
        _split_pieces(blend, _whole_face(blend, surface), _keeps(surface, ends), extra_cuts)
    piece_edges = [p.Edges for p in pieces]          # each access builds the list anew
    for end, cut in blend.cuts:
        if not any(e.isSame(cut.edge) for edges in piece_edges for e in edges):
            # the splitter did not cut along it: an end face meeting the blend so
            # obliquely that the cut runs far along it (a quarter cylinder's rim under
            # a steeply tilted top)
            raise RoundError("the end face does not trim the blend cleanly here (its cut "
                             "runs %.2g mm along the blend)" % abs(cut.t1 - cut.t0),
                             end.vertex_name)
    if len(pieces) != len(chain.links):
        raise RoundError("the blend could not be cut into one face per edge (%d pieces for "
                         "%d edges)" % (len(pieces), len(chain.links)), blend.name)
    cut_edges = [cut.edge for _, cut in blend.cuts] + [edge for edge, _ in extra_cuts]
    for piece, edges in zip(pieces, piece_edges):
        for edge in edges:
            if any(edge.isSame(c) for c in cut_edges):
                continue
            t = 0.5 * (edge.FirstParameter + edge.LastParameter)
            u, v = brep_edit.uv_on_face(piece, edge, t)
            if abs(v) < 1e-6 or abs(v - 1.0) < 1e-6:
                side = 0 if v < 0.5 else 1
                link = blend.source.link_index(u)
                s_v = np.array(tuple(surface.getDN(u, float(side), 0, 1)))
                keep = -s_v if side == 0 else s_v          # away from the blend
                blend.contacts.append((edge, chain.links[link].faces[side], keep))
    if len(blend.contacts) != 2 * len(chain.links):
        raise RoundError("the blend's contact curves could not be isolated", blend.name)
    blend.pieces = pieces
