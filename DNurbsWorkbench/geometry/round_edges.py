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
import Part

from . import brep_edit
from .blend_patch import Tolerances, build_patch
from .contact import ContactFailure
from .continuity import shape_seams
from .edge_kind import edge_shape
from .end_trim import EndCut
from .errors import RadiusTooLarge, RoundError
from .spine import Spine
from .topology import edge_ends, edge_faces, element_index, resolve_edges, tangent_continuations

CONTINUITIES = ("G1", "G2")

# limits the result must meet at every new seam (the checker's numbers)
SEAM_GAP = 1e-7          # mm
SEAM_ANGLE = 1e-4        # degrees
SEAM_R_DK = 1e-3         # radius * |curvature jump|, G2 only


@dataclass
class EdgeBlend:
    """Everything built for one selected edge."""
    name: str
    edge: object
    faces: list
    spine: object
    ends: list
    patch: object = None
    cuts: list = field(default_factory=list)     # (EdgeEnd, EndCut)
    face: object = None                          # the trimmed blend Part.Face
    contacts: list = field(default_factory=list)  # (Part.Edge, face index 0/1)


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


def _check_shared_vertices(shape, named):
    """Refuse selected edges that meet at a vertex (vertex blends come later)."""
    owner = {}
    for name, edge in named:
        for vertex in edge.Vertexes:
            index = element_index(shape, vertex, "Vertexes")
            if index in owner and owner[index] != name:
                raise RoundError("the selected edges %s and %s meet here; rounding edges that "
                                 "meet at a vertex (vertex blends) is not supported yet"
                                 % (owner[index], name), "Vertex%d" % (index + 1))
            owner[index] = name


def _check_edge_shape(blend):
    """Dihedral angle and convexity along the edge."""
    edge = blend.edge
    first, last = edge.ParameterRange
    kinds = []
    for s in np.linspace(0.1, 0.9, 5):
        shape = edge_shape(edge, blend.faces[0], blend.faces[1], first + s * (last - first))
        angle = math.degrees(shape.angle)
        if angle > 178.0:
            raise RoundError("the faces meet tangentially there (%.1f degrees); there is no "
                             "sharp edge to round" % angle, blend.name)
        if angle < 2.0:
            raise RoundError("the faces meet at %.1f degrees, too sharp to round" % angle,
                             blend.name)
        kinds.append(shape.convex)
    if len(set(kinds)) != 1:
        raise RoundError("changes from convex to concave along its length; split it first",
                         blend.name)


def _inside(face, surf, point, tol):
    u, v = surf.parameter(point)
    return face.isPartOfDomain(u, v)


def _fits(edge, faces, radius, probes):
    """True when the rolling ball of ``radius`` touches both faces inside them."""
    spine = Spine(edge, faces[0], faces[1], radius)
    try:
        for t in probes:
            ball = spine.contact(t)
            if not (_inside(faces[0], spine.s1, ball.p1, 0) and
                    _inside(faces[1], spine.s2, ball.p2, 0)):
                return False
    except ContactFailure:
        return False
    return True


def _radius_limit(blend, radius):
    """Raise RadiusTooLarge when the ball leaves the faces; bisect for the limit."""
    first, last = blend.edge.ParameterRange
    probes = first + (last - first) * np.linspace(0.02, 0.98, 9)
    if _fits(blend.edge, blend.faces, radius, probes):
        return
    lo, hi = 0.0, radius
    for _ in range(14):
        mid = 0.5 * (lo + hi)
        if _fits(blend.edge, blend.faces, mid, probes):
            lo = mid
        else:
            hi = mid
    raise RadiusTooLarge(blend.name, radius, lo if lo > 0 else None)


def _extension(blend):
    """Parameter length by which to extend the blend beyond each open end."""
    spine = blend.spine
    width = spine.radius * (1.0 + 1.0 / math.tan(0.5 * spine.shape.angle))
    out = []
    for end in blend.ends:
        _, axis = spine.plane(end.param)
        u, v = end.face.Surface.parameter(end.vertex.Point)
        n3 = np.array(tuple(end.face.normalAt(u, v)))
        tilt = math.acos(min(1.0, abs(float(n3.dot(axis)))))
        if tilt > math.radians(80):
            raise RoundError("the end face meets %s almost tangentially; the blend cannot be "
                             "ended there" % blend.name, end.vertex_name)
        out.append(1.5 * width * (1.0 + math.tan(tilt)) / spine.speed(end.param))
    return out


def _build_edge(blend, continuity, fullness, tol):
    spine = blend.spine
    first, last = blend.edge.ParameterRange
    if blend.edge.isClosed():
        t_lo, t_hi = first, last
    else:
        ext = _extension(blend)
        lo_end = min(blend.ends, key=lambda e: e.param)
        ext_lo = ext[blend.ends.index(lo_end)]
        ext_hi = ext[1 - blend.ends.index(lo_end)]
        t_lo, t_hi = first - ext_lo, last + ext_hi
    try:
        blend.patch = build_patch(spine, t_lo, t_hi, continuity, fullness, tol)
    except ContactFailure as exc:
        raise RoundError("the rolling ball cannot follow the faces beyond the edge's ends (%s)"
                         % exc, blend.name) from None
    except ArithmeticError as exc:
        raise RoundError(str(exc), blend.name) from None
    surface = blend.patch.surface
    face = Part.Face(surface)
    if blend.patch.flipped:
        face.reverse()
    if blend.ends:
        t_mid = 0.5 * (first + last)
        pairs = []
        for end in blend.ends:
            try:
                cut = EndCut(surface, end.face, end.param)
            except ArithmeticError as exc:
                raise RoundError("the blend cannot be cut by the end face (%s)" % exc,
                                 end.vertex_name) from None
            blend.cuts.append((end, cut))
            t_cut = 0.5 * (cut.t0 + cut.t1)
            s_u = np.array(tuple(surface.getDN(t_cut, 0.5, 1, 0)))
            keep = s_u if t_cut < t_mid else -s_u
            pairs.append((brep_edit.left_oriented(cut.edge, face, keep), face))
        pieces = Part.makeSplitShape(face, pairs)[1]
        if len(pieces) != 1:
            raise RoundError("the end faces do not cut the blend cleanly", blend.name)
        face = pieces[0]
    blend.face = face
    for edge in face.Edges:
        if any(edge.isSame(cut.edge) for _, cut in blend.cuts):
            continue
        t = 0.5 * (edge.FirstParameter + edge.LastParameter)
        u, v = surface.parameter(edge.valueAt(t))
        if abs(v) < 1e-6:
            blend.contacts.append((edge, 0, u))
        elif abs(v - 1.0) < 1e-6:
            blend.contacts.append((edge, 1, u))
    if len(blend.contacts) != 2:
        raise RoundError("the blend's contact curves could not be isolated", blend.name)


def _split_pairs(blend):
    pairs = []
    surface = blend.patch.surface
    for edge, side, u in blend.contacts:
        s_v = np.array(tuple(surface.getDN(u, float(side), 0, 1)))
        keep = -s_v if side == 0 else s_v          # away from the blend
        pairs.append((brep_edit.left_oriented(edge, blend.faces[side], keep), blend.faces[side]))
    return pairs


def _assemble(shape, blends):
    pairs = [p for b in blends for p in _split_pairs(b)]
    left, connected = Part.makeSplitShape(shape, pairs)
    faces = []
    for f in list(connected) + list(left):
        if not any(f.isSame(g) for g in faces):
            faces.append(f)
    kept = []
    for f in faces:
        if any(e.isSame(b.edge) for b in blends for e in f.Edges):
            continue                                # the strip between edge and contact curve
        for b in blends:
            for end, cut in b.cuts:
                if any(v.isSame(end.vertex) for v in f.Vertexes):
                    blend_cut = [e for e in b.face.Edges if e.isSame(cut.edge)][0]
                    try:
                        f = brep_edit.replace_corner(f, end.vertex, blend_cut)
                    except brep_edit.CornerMismatch as exc:
                        raise RoundError("cannot rebuild the end face (%s)" % exc,
                                         end.vertex_name) from None
        kept.append(f)
    shell = Part.Shell(kept + [b.face for b in blends])
    if not shell.isClosed():
        raise RoundError("the rounded faces do not close up (the blends may overlap each "
                         "other or run off their faces)")
    solid = Part.Solid(shell)
    if solid.Volume < 0:
        solid.reverse()
    return solid


def _validate(solid, blends, radius, continuity, samples):
    if not solid.isValid():
        raise RoundError("the rounded solid is not valid (the blends may overlap each other "
                         "or other faces)")
    if len(solid.Shells) != 1 or not solid.Shells[0].isClosed():
        raise RoundError("the rounded solid is not closed")
    faces = []
    for b in blends:
        match = [f for f in solid.Faces if f.isSame(b.face)]
        faces.extend(match)
    seams = shape_seams(solid, faces, samples=samples, radius=radius)
    worst = {"gap": 0.0, "angle": 0.0, "r_dk": 0.0}
    for s in seams:
        if not s["smooth"]:
            worst["gap"] = max(worst["gap"], s["gap"])
            continue
        worst["gap"] = max(worst["gap"], s["gap"])
        worst["angle"] = max(worst["angle"], s["angle"])
        worst["r_dk"] = max(worst["r_dk"], s["r_dk"])
    if worst["gap"] > SEAM_GAP or worst["angle"] > SEAM_ANGLE or (
            continuity == "G2" and worst["r_dk"] > SEAM_R_DK):
        raise RoundError("the blend misses its continuity limits (gap %.2g mm, angle %.2g deg, "
                         "r*dk %.2g)" % (worst["gap"], worst["angle"], worst["r_dk"]))
    return worst


def round_edges(shape, edges, radius, continuity="G2", fullness=0.9, validate=True,
                seam_samples=24, report=None, **options):
    """Round ``edges`` of the solid ``shape`` with blends of ``radius`` mm.

    Parameters
    ----------
    shape : Part.Shape holding one solid.
    edges : iterable of Part.Edge (of ``shape``) or names such as "Edge5".
    radius : float, mm; the contact curves are where a rolling ball of this
        radius touches the two faces, as for ``shape.makeFillet(radius, edges)``.
    continuity : "G1" (tangent planes agree) or "G2" (normal curvatures too).
    fullness : float > 0, the section's tangent length relative to the ball's
        arc (the shape control; larger is fuller).  Default 0.9.
    validate : measure every new seam with the independent checker and refuse
        to return a solid that misses the limits (recommended).
    report : optional dict filled with timings and measured seam numbers.

    Returns a Part.Solid.  Raises RoundError (a ValueError) naming the edge or
    vertex and the reason when rounding is impossible as asked.
    """
    unknown = set(options) - {"tolerances"}
    if unknown:
        raise RoundError("unknown option(s): %s" % ", ".join(sorted(unknown)))
    start = time.perf_counter()
    radius = _check_arguments(shape, radius, continuity)
    if not fullness > 0:
        raise RoundError("fullness must be positive, got %r" % (fullness,))
    tol = options.get("tolerances") or Tolerances()
    solid_in = shape.Solids[0]
    named = resolve_edges(solid_in, edges)
    _check_shared_vertices(solid_in, named)
    blends = []
    for name, edge in named:
        faces = edge_faces(solid_in, name, edge)
        ends = edge_ends(solid_in, name, edge, faces)
        for end in ends:
            for other in tangent_continuations(solid_in, edge, end.vertex):
                index = element_index(solid_in, other, "Edges")
                raise RoundError("continues tangentially into Edge%d at %s; tangent chains "
                                 "are not supported yet" % (index + 1, end.vertex_name), name)
        blend = EdgeBlend(name, edge, faces, None, ends)
        _check_edge_shape(blend)
        _radius_limit(blend, radius)
        blend.spine = Spine(edge, faces[0], faces[1], radius, name)
        blends.append(blend)
    for blend in blends:
        _build_edge(blend, continuity, fullness, tol)
    built = time.perf_counter()
    solid = _assemble(solid_in, blends)
    assembled = time.perf_counter()
    worst = _validate(solid, blends, radius, continuity, seam_samples) if validate else None
    if report is not None:
        report.update({
            "time_build": built - start, "time_assemble": assembled - built,
            "time_validate": time.perf_counter() - assembled,
            "seams": worst, "samples": [b.patch.report for b in blends],
        })
    return solid
