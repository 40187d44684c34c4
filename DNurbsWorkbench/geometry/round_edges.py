# SPDX-License-Identifier: GPL-3.0-or-later
"""``round_edges``: curvature-continuous rounding of solid edges (paper section 7.3).

For every selected edge a blend patch spans the strip between the contact curves
of a rolling ball of the given radius (so the result compares one to one with
``shape.makeFillet(radius, edges)``).  Along both contact curves the patch meets
the faces with position, tangent-plane and, for G2, normal-curvature
continuity.  The faces are split at the contact curves, the end faces get their
corners replaced by the blend's end curves, and the result is validated before
it is returned.
"""

from dataclasses import dataclass, field
import math
import time

import numpy as np
import FreeCAD
import Part

from . import brep_edit
from .blend_patch import (Tolerances, build_patch, join_patches, joined_basis, midpoint_errors,
                          orientation_flipped, surface_from_net)
from .chain import ChainSource, build_chain
from .contact import ContactFailure
from .continuity import shape_seams
from .dnurbs_blend import V_DEGREE, Shape, relax_blend, section_basis
from .edge_kind import edge_shape
from .end_trim import EndCut
from .errors import RadiusTooLarge, RoundError
from .revolved import revolved_source
from .spine import Spine
from .topology import element_index, resolve_edges

CONTINUITIES = ("G1", "G2")

# limits the result must meet at every new seam (the checker's numbers)
SEAM_GAP = 1e-7          # mm
SEAM_ANGLE = 1e-4        # degrees
SEAM_R_DK = 1e-3         # radius * |curvature jump|, G2 only


@dataclass
class ChainBlend:
    """Everything built for one chain of edges."""
    chain: object
    source: object = None
    patches: list = field(default_factory=list)
    surface: object = None
    cuts: list = field(default_factory=list)      # (EdgeEnd, EndCut) at open ends
    pieces: list = field(default_factory=list)    # blend faces, one per link
    vb: object = None                             # the v (across) basis of the D-NURBS net
    flipped: bool = False
    net: object = None
    relax: dict = field(default_factory=dict)
    contacts: list = field(default_factory=list)  # (Part.Edge, face, keep (3,))

    @property
    def name(self):
        return self.chain.name


def _check_arguments(shape, radius, continuity):
    if not isinstance(shape, Part.Shape) or shape.isNull():
        raise RoundError("the shape to round is empty or not a Part shape")
    if len(shape.Solids) != 1:
        raise RoundError("the shape to round must be one solid (it has %d)" % len(shape.Solids))
    try:
        radius = float(radius)
    except (TypeError, ValueError):
        raise RoundError("radius must be a number of millimetres, got %r" % (radius,)) from None
    if not radius > 0 or not math.isfinite(radius):
        raise RoundError("radius must be positive, got %g mm" % radius)
    if continuity not in CONTINUITIES:
        raise RoundError("continuity must be 'G1' or 'G2', got %r" % (continuity,))
    return radius


def _check_shared_vertices(shape, chains):
    """Refuse chains that meet at a vertex (vertex blends come later)."""
    owner = {}
    for chain in chains:
        for link in chain.links:
            for vertex in link.edge.Vertexes:
                index = element_index(shape, vertex, "Vertexes")
                if index in owner and owner[index] is not chain:
                    raise RoundError("the selected edges %s and %s meet here; rounding edges "
                                     "that meet at a vertex (vertex blends) is not supported "
                                     "yet" % (owner[index].name, link.name),
                                     "Vertex%d" % (index + 1))
                owner[index] = chain


def _check_edge_shape(link):
    """Dihedral angle and convexity along one edge."""
    edge = link.edge
    first, last = edge.ParameterRange
    kinds = []
    for s in np.linspace(0.1, 0.9, 5):
        shape = edge_shape(edge, link.faces[0], link.faces[1], first + s * (last - first))
        angle = math.degrees(shape.angle)
        if angle > 178.0:
            raise RoundError("the faces meet tangentially there (%.1f degrees); there is no "
                             "sharp edge to round" % angle, link.name)
        if angle < 2.0:
            raise RoundError("the faces meet at %.1f degrees, too sharp to round" % angle,
                             link.name)
        kinds.append(shape.convex)
    if len(set(kinds)) != 1:
        raise RoundError("changes from convex to concave along its length; split it first",
                         link.name)


def _inside(face, surf, point, tol):
    u, v = surf.parameter(point)
    return face.isPartOfDomain(u, v)


def _fits(edge, faces, radius, probes):
    """True when the rolling ball of ``radius`` touches both faces inside them.

    Also where a face curves round the ball (a hole's wall, a convex cylinder
    seen from inside the material) the ball must be smaller than the face's
    radius of curvature there: the offset surface S - side r n stays regular
    while 1 + side r kappa > 0 for both principal curvatures kappa.
    """
    spine = Spine(edge, faces[0], faces[1], radius)
    try:
        for t in probes:
            ball = spine.contact(t)
            for face, surf, p, uv in ((faces[0], spine.s1, ball.p1, ball.uv1),
                                      (faces[1], spine.s2, ball.p2, ball.uv2)):
                if not _inside(face, surf, p, 0):
                    return False
                if min(1.0 + spine.side * radius * k
                       for k in surf.principal_curvatures(*uv)) < 1e-6:
                    return False
    except ContactFailure:
        return False
    return True


def _radius_limit(link, radius):
    """Raise RadiusTooLarge when the ball leaves the faces; bisect for the limit."""
    first, last = link.edge.ParameterRange
    probes = first + (last - first) * np.linspace(0.02, 0.98, 9)
    if _fits(link.edge, link.faces, radius, probes):
        return
    lo, hi = 0.0, radius
    for _ in range(14):
        mid = 0.5 * (lo + hi)
        if _fits(link.edge, link.faces, mid, probes):
            lo = mid
        else:
            hi = mid
    raise RadiusTooLarge(link.name, radius, lo if lo > 0 else None)


def _extension(blend):
    """Arc length by which to extend the blend beyond each open end of the chain."""
    chain = blend.chain
    out = []
    for end, link in zip(chain.ends, (chain.links[0], chain.links[-1])):
        spine = link.spine
        width = spine.radius * (1.0 + 1.0 / math.tan(0.5 * spine.shape.angle))
        _, axis = spine.plane(end.param)
        u, v = end.face.Surface.parameter(end.vertex.Point)
        n3 = np.array(tuple(end.face.normalAt(u, v)))
        tilt = math.acos(min(1.0, abs(float(n3.dot(axis)))))
        if tilt > math.radians(80):
            raise RoundError("the end face meets %s almost tangentially; the blend cannot be "
                             "ended there" % link.name, end.vertex_name)
        # the end cut reaches width * tan(tilt) past the vertex's section plane
        out.append(width * (0.3 + 1.2 * math.tan(tilt)))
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


def _build_surface(blend, continuity, tol, shortcuts=True, method="dnurbs", shape=None):
    """Sample the sections adaptively, then (method "dnurbs") relax the joined net.

    The closed-form quintic sections decide where to sample; the D-NURBS net on
    those samples is checked half-way between them again and refined until the
    relaxed surface, too, meets the tolerances.
    """
    chain = blend.chain
    links = chain.links
    if shortcuts:
        turned = revolved_source(blend.source)
        if turned is not None:
            blend.source = turned
    ext = [0.0, 0.0] if chain.closed else _extension(blend)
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
    for left, right in zip(blend.patches[:-1], blend.patches[1:]):
        if np.abs(left.poles[-1] - right.poles[0]).max() > 1e-9:
            raise RoundError("the faces along the tangent chain change away from its joints; "
                             "such chains are not supported yet", blend.name)
    if method == "closed_form":
        blend.surface = join_patches(blend.patches)
        blend.flipped = blend.patches[0].flipped
        return
    tol = tol or Tolerances()
    for _ in range(4):
        joined = joined_basis(blend.patches, chain.closed and len(blend.patches) > 1)
        try:
            net, result = relax_blend(blend.patches, joined, continuity, shape, blend.vb,
                                      chain.closed)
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


def _isoline_edge(surface, u):
    line = Part.Geom2d.Line2dSegment(FreeCAD.Base.Vector2d(u, 0.0), FreeCAD.Base.Vector2d(u, 1.0))
    return line.toShape(surface, 0.0, 1.0)


def _build_faces(blend):
    """Trim the blend at the chain ends, cut it at the joints: one face per link."""
    chain, surface = blend.chain, blend.surface
    face = Part.Face(surface)
    if blend.flipped:
        face.reverse()
    pairs = []
    for end, s_end in zip(chain.ends, (0.0, chain.length)):
        t_guess = s_end
        try:
            cut = EndCut(surface, end.face, t_guess)
        except ArithmeticError as exc:
            raise RoundError("the blend cannot be cut by the end face (%s)" % exc,
                             end.vertex_name) from None
        blend.cuts.append((end, cut))
        t_cut = 0.5 * (cut.t0 + cut.t1)
        s_u = np.array(tuple(surface.getDN(t_cut, 0.5, 1, 0)))
        keep = s_u if s_end == 0.0 else -s_u
        pairs.append((brep_edit.left_oriented(cut.edge, face, keep), face))
    joints = [link.s0 for link in chain.links[1:]]
    for s_joint in joints:
        edge = _isoline_edge(surface, s_joint)
        s_u = np.array(tuple(surface.getDN(s_joint, 0.5, 1, 0)))
        pairs.append((brep_edit.left_oriented(edge, face, s_u), face))
    if pairs:
        left, connected = Part.makeSplitShape(face, pairs)
        pieces = []
        for f in list(connected) + list(left):
            if not any(f.isSame(g) for g in pieces):
                pieces.append(f)
    else:
        pieces = [face]
    if len(pieces) != len(chain.links):
        raise RoundError("the blend could not be cut into one face per edge (%d pieces for "
                         "%d edges)" % (len(pieces), len(chain.links)), blend.name)
    cut_edges = [cut.edge for _, cut in blend.cuts]
    for piece in pieces:
        for edge in piece.Edges:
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


def _check_overlaps(shape, blends):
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


def _explain_shared(shape, blends, error):
    """A clearer error when the failing blends share a face (they likely overlap)."""
    for i, a in enumerate(blends):
        for b in blends[i + 1:]:
            for _, fa, _ in a.contacts:
                if any(fa.isSame(fb) for _, fb, _ in b.contacts):
                    index = element_index(shape, fa, "Faces")
                    return RoundError("the blends of %s and %s overlap or touch on Face%d (%s); "
                                      "use a smaller radius" % (a.name, b.name, index + 1, error))
    return error


def _assemble(shape, blends):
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


SEWING_TOLERANCE = 1e-6      # mm; the faces meet within 1e-7 mm where they should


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


def _validate(solid, blends, radius, continuity, samples):
    """Measure every seam of the blend faces; raise unless all limits hold.

    Returns the worst numbers.  ``r_dk`` is measured where a blend meets a face;
    where two blend faces of a tangent chain meet, the blend can only be G1 (the
    chain's own faces jump in curvature along the chain there: a line running into
    an arc), so that jump is reported as ``r_dk_joints`` and not held to the G2 limit.
    """
    if not solid.isValid():
        raise RoundError("the rounded solid is not valid (the blends may overlap each other "
                         "or other faces)")
    if len(solid.Shells) != 1 or not solid.Shells[0].isClosed():
        raise RoundError("the rounded solid is not closed")
    worst = {"gap": 0.0, "angle": 0.0, "r_dk": 0.0, "r_dk_joints": 0.0}
    all_pieces = [p for b in blends for p in b.pieces]
    faces = solid.Faces
    for b in blends:
        pieces = [f for f in faces if any(f.isSame(p) for p in b.pieces)]
        for seam in shape_seams(solid, pieces, samples=samples, radius=radius):
            worst["gap"] = max(worst["gap"], seam["gap"])
            if not seam["smooth"]:
                continue
            worst["angle"] = max(worst["angle"], seam["angle"])
            joint = all(any(faces[i - 1].isSame(p) for p in all_pieces) for i in seam["faces"])
            key = "r_dk_joints" if joint else "r_dk"
            worst[key] = max(worst[key], seam["r_dk"])
    if worst["gap"] > SEAM_GAP or worst["angle"] > SEAM_ANGLE or (
            continuity == "G2" and worst["r_dk"] > SEAM_R_DK):
        raise RoundError("the blend misses its continuity limits (gap %.2g mm, angle %.2g deg, "
                         "r*dk %.2g)" % (worst["gap"], worst["angle"], worst["r_dk"]))
    return worst


def round_edges(shape, edges, radius, continuity="G2", fullness=1.0, tension=0.0,
                validate=True, seam_samples=17, report=None, **options):
    """Round ``edges`` of the solid ``shape`` with blends of ``radius`` mm.

    Parameters
    ----------
    shape : Part.Shape holding one solid.
    edges : iterable of Part.Edge (of ``shape``) or names such as "Edge5".
    radius : float, mm; the contact curves are where a rolling ball of this
        radius touches the two faces, as for ``shape.makeFillet(radius, edges)``.
    continuity : "G1" (tangent planes agree) or "G2" (normal curvatures too).
    fullness : float > 0, the section's tangent length at the contact curves
        relative to the ball's arc (larger is fuller).  Default 1.0: the
        removed volume stays within 0.87-1.02 of Part Fillet's for dihedral angles
        30-150 degrees, and the largest curvature across the blend 1.3-1.6 / r.
    tension : float >= 0, membrane stiffness relative to bending in the D-NURBS
        energy (eq. 15); larger pulls the blend flatter between its fixed rows.
        Default 0 (a thin plate).
    validate : measure every new seam with the independent checker and refuse
        to return a solid that misses the limits (recommended).
    report : optional dict filled with timings and measured seam numbers.
    method : (option) "dnurbs" (default): the blend is a D-NURBS patch relaxed to
        minimal energy under the continuity constraints; "closed_form": the
        fully determined quintic sections (the relaxation's starting net).
    poles_across : (option) control points across the blend, >= 6 (default 8).
    shortcuts : (option) on rims of solids of revolution, solve the rolling ball
        once and turn that section round the axis (default True); False solves
        every section.

    Returns a Part.Solid.  Raises RoundError (a ValueError) naming the edge or
    vertex and the reason when rounding is impossible as asked.
    """
    unknown = set(options) - {"tolerances", "shortcuts", "method", "poles_across"}
    if unknown:
        raise RoundError("unknown option(s): %s" % ", ".join(sorted(unknown)))
    start = time.perf_counter()
    radius = _check_arguments(shape, radius, continuity)
    if not fullness > 0:
        raise RoundError("fullness must be positive, got %r" % (fullness,))
    if not tension >= 0:
        raise RoundError("tension must be zero or positive, got %r" % (tension,))
    method = options.get("method", "dnurbs")
    if method not in ("dnurbs", "closed_form"):
        raise RoundError("method must be 'dnurbs' or 'closed_form', got %r" % (method,))
    tol = options.get("tolerances") or Tolerances()
    solid_in = shape.Solids[0]
    named = resolve_edges(solid_in, edges)
    names_by_index = {element_index(solid_in, e, "Edges"): n for n, e in named}
    chains = []
    for name, edge in named:
        if any(link.edge.isSame(edge) for c in chains for link in c.links):
            continue
        chains.append(build_chain(solid_in, name, edge, names_by_index))
    _check_shared_vertices(solid_in, chains)
    blends = []
    for chain in chains:
        for link in chain.links:
            _check_edge_shape(link)
            _radius_limit(link, radius)
        blend = ChainBlend(chain)
        blend.vb = section_basis(options.get("poles_across", 8))
        blend.source = ChainSource(chain, radius, fullness, continuity)
        blends.append(blend)
    for blend in blends:
        try:
            _build_surface(blend, continuity, tol, options.get("shortcuts", True),
                           method, Shape(tension))
            _build_faces(blend)
        except Part.OCCError as exc:
            raise RoundError("OpenCASCADE could not build the blend (%s)" % (exc,),
                             blend.name) from None
    built = time.perf_counter()
    _check_overlaps(solid_in, blends)
    try:
        solid = _assemble(solid_in, blends)
    except RoundError as exc:
        raise _explain_shared(solid_in, blends, exc) from None
    except Part.OCCError as exc:
        raise _explain_shared(solid_in, blends, RoundError(
            "OpenCASCADE could not assemble the rounded faces (%s)" % (exc,))) from None
    assembled = time.perf_counter()
    worst = _validate(solid, blends, radius, continuity, seam_samples) if validate else None
    if report is not None:
        report.update({
            "time_build": built - start, "time_assemble": assembled - built,
            "time_validate": time.perf_counter() - assembled,
            "seams": worst, "samples": [p.report for b in blends for p in b.patches],
            "relax": [b.relax for b in blends],
        })
    return solid
