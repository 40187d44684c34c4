# SPDX-License-Identifier: GPL-3.0-or-later
"""``round_edges``: curvature-continuous rounding of solid edges (paper section 7.3).

For every selected edge a blend patch spans the strip between the contact curves
of a rolling ball of the given radius (so the result compares one to one with
``shape.makeFillet(radius, edges)``).  Along both contact curves the patch meets
the faces with position, tangent-plane and, for G2, normal-curvature
continuity.  The faces are split at the contact curves, the end faces get their
corners replaced by the blend's end curves, and the result is validated before
it is returned.

Where selected edges meet at a vertex (vertex_plan.py): three of one kind get a
corner patch (corner_patch.py); four or more of one kind, all the vertex's
edges, get several corner patches joined by blends (apex_plan.py); mixed kinds
are rounded in two passes (stages.py); anything else is refused naming the vertex.
In G2 a corner whose blends' end sections meet skewed gets blends with "flat
ends": at those sections' contacts their cubic terms across are the face's
(flat_ends.py).
"""

from dataclasses import dataclass, field
import time

import Part

from . import call_cache
from ._blas import one_blas_thread
from .apex_plan import Crossing, split_apex
from .assembly import assemble, check_overlaps, explain_shared
from .blend_faces import build_faces, build_surface
from .blend_patch import Tolerances
from .chain import ChainSource, build_chain
from .dnurbs_blend import Shape, section_basis
from .corner_faces import build_corner
from .errors import RoundError
from .flat_ends import flat_section_basis, plan_skewed_corners, skewed_on_curved
from .miter import keep_direction, miter_cut
from .round_checks import check_arguments, check_edge_shape, radius_limit
from .setback_faces import (apply_setback, check_setback, refuse_unless_corner,
                            setback_corners)
from .stages import round_in_stages
from .topology import index_in, resolve_edges
from .validation import validate as validate_result
from .vertex_plan import classify, meetings, setup_corner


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
    rows: str = None                              # continuity of its rows, if not the pass's
    flats: list = field(default_factory=list)     # flat_ends.FlatEnd: skewed G2 corners' sections

    @property
    def name(self):
        return self.chain.name


def _covered_span(chain, link):
    """Edge-parameter range of ``link`` the blend covers, when it stops short of an end
    at a corner section; None for the whole edge."""
    lo, hi = link.s0, link.s1
    if chain.closed:
        return None
    if link is chain.links[0] and chain.ends[0].kind == "corner":
        lo = chain.ends[0].s_cut
    if link is chain.links[-1] and chain.ends[1].kind == "corner":
        hi = chain.ends[1].s_cut
    if (lo, hi) == (link.s0, link.s1):
        return None
    return tuple(sorted((link.t_of(lo), link.t_of(hi))))


def round_edges(shape, edges, radius, continuity="G2", fullness=1.0, tension=0.0,
                validate=True, seam_samples=17, report=None, setback=0.0, **options):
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
    setback : mm >= 0 (default 0).  Where three rounded edges meet at a corner of
        three planar faces, each blend stops this much further back from the
        vertex and two patches fill the six-sided corner between the blends' ends
        and curves on the faces (setback_corner.py).  0 is the corner patch.
    method : (option) "dnurbs" (default): the blend is a D-NURBS patch relaxed to
        minimal energy under the continuity constraints; "closed_form": the
        fully determined quintic sections (the relaxation's starting net).
    poles_across : (option) control points across the blend, >= 6 (default 8).
    shortcuts : (option) on rims of solids of revolution, solve the rolling ball
        once and turn that section round the axis (revolved.py); on a straight edge
        between faces that are unchanged along it (planes, cylinders and extrusions
        parallel to it), solve it once and move it along the edge (translated.py).
        Default True; False solves every section.

    Returns a Part.Solid.  Raises RoundError (a ValueError) naming the edge or
    vertex and the reason when rounding is impossible as asked.
    """
    unknown = set(options) - {"tolerances", "shortcuts", "method", "poles_across"}
    if unknown:
        raise RoundError("unknown option(s): %s" % ", ".join(sorted(unknown)))
    start = time.perf_counter()
    radius = check_arguments(shape, radius, continuity)
    if not fullness > 0:
        raise RoundError("fullness must be positive, got %r" % (fullness,))
    if not tension >= 0:
        raise RoundError("tension must be zero or positive, got %r" % (tension,))
    setback = check_setback(setback)
    method = options.get("method", "dnurbs")
    if method not in ("dnurbs", "closed_form"):
        raise RoundError("method must be 'dnurbs' or 'closed_form', got %r" % (method,))
    settings = _Settings(radius, continuity, fullness, tension, method,
                         options.get("tolerances") or Tolerances(), options.get("shortcuts", True),
                         options.get("poles_across", 8), validate, seam_samples, setback)
    solid_in = shape.Solids[0]
    named = resolve_edges(solid_in, edges)
    with one_blas_thread(), call_cache.one_call():
        plan = _Plan(solid_in, named, settings)
        if not plan.sequence:
            solid, info = plan.round()
        else:
            solid, info = round_in_stages(plan, named, settings, _Plan)
    if report is not None:
        info["time_total"] = time.perf_counter() - start
        report.update(info)
    return solid


@dataclass
class _Settings:
    radius: float
    continuity: str
    fullness: float
    tension: float
    method: str
    tolerances: object
    shortcuts: bool
    poles_across: int
    validate: bool
    seam_samples: int
    setback: float = 0.0


class _Plan:
    """Chains, their blends and the vertices where they meet, for one rounding pass.

    forbidden : [(Part.Edge, name)] original edges no chain may run along (a later
    stage's tangent chain must not swallow edges the user did not select).
    """

    def __init__(self, solid, named, settings, forbidden=()):
        self.solid, self.settings = solid, settings
        names_by_index = {index_in(solid, e, "Edges"): n for n, e in named}
        chains = []
        for name, edge in named:
            if any(link.edge.isSame(edge) for c in chains for link in c.links):
                continue
            chains.append(build_chain(solid, name, edge, names_by_index))
        for chain in chains:
            for link in chain.links:
                _not_along(link, forbidden)
                check_edge_shape(link)
        self.chains = chains
        self.blends = [self._blend_of(chain) for chain in chains]
        self.meetings = meetings(solid, chains)
        for meeting in self.meetings:
            classify(solid, chains, meeting)
            if settings.setback:
                refuse_unless_corner(meeting)
        self.sequence = [m for m in self.meetings if m.kind == "sequence"]
        if not self.sequence:
            self._split_apexes()

    def _blend_of(self, chain):
        st = self.settings
        blend = ChainBlend(chain)
        blend.vb = section_basis(st.poles_across)
        blend.source = ChainSource(chain, st.radius, st.fullness, st.continuity)
        return blend

    def _split_apexes(self):
        """Replace each apex by its corners; its crossings join the chains."""
        out = []
        for meeting in self.meetings:
            if meeting.kind != "apex":
                out.append(meeting)
                continue
            count = len(self.chains)
            out += split_apex(self.solid, meeting, self.chains, self.settings.radius)
            self.blends += [self._blend_of(c) for c in self.chains[count:]]
        if len(out) != len(self.meetings) and self.settings.continuity == "G1":
            self._hold_g2_rows(ball=True)
        self.meetings = out

    def _hold_g2_rows(self, ball):
        """Give every blend of the pass the G2 rows, to the faces' curvature plus the
        rolling ball's if ``ball``."""
        # an apex's corners meet at other than right angles: there a G1 corner patch
        # exists only where the blends' second fundamental forms agree at its
        # corners (its twist poles are fixed by both sides), and the blends' own G1
        # curvatures across differ.  Third rows held to the faces' curvature plus
        # the rolling ball's (r dk = 1 at the contacts, as Part Fillet's) make
        # them agree and keep the corners round; corners elsewhere in the pass
        # meet these blends too
        for blend in self.blends:
            blend.rows = "G2"
            blend.source.hold_g2_rows(-blend.source.side / self.settings.radius if ball
                                      else 0.0)

    def round(self):
        """(solid, report) of this pass; RoundError when it cannot be done."""
        start = time.perf_counter()
        st, solid_in, chains, blends = self.settings, self.solid, self.chains, self.blends
        for meeting in self.meetings:
            setup_corner(meeting, chains, st.radius)
        if st.setback:
            for meeting in self.meetings:
                apply_setback(meeting, chains, st.setback)   # once every corner has its ball
        else:
            # a skewed corner patch exists only if its blends' end sections agree with
            # the faces to higher order at its contacts (flat_ends.py); set-back corners
            # are filled by two patches that need no such agreement
            corners = [m for m in self.meetings if m.kind == "corner"]
            sources = [b.source for b in blends]
            flat = st.continuity == "G2"
            if (st.continuity == "G1" and not any(b.rows for b in blends)
                    and skewed_on_curved(corners, chains, sources)):
                # skewed on a curved face a G1 corner has the apex's trouble, and the
                # G2 corner's: there the blends get the G2 rows and flat ends.  Not the
                # ball's curvature: it is added along the section plane, and where a
                # contact curve on a curved face runs oblique to it the blend cannot
                # meet it measured across the contact (r dk stalled at 6e-4 on the
                # tilted rim)
                self._hold_g2_rows(ball=False)
                flat = True
            if flat:
                for index, flats in plan_skewed_corners(corners, chains, sources).items():
                    blends[index].flats = flats
                    blends[index].vb = flat_section_basis(st.poles_across)
        for chain in chains:
            if isinstance(chain, Crossing):
                continue                # checked when the apex was split
            for link in chain.links:
                radius_limit(link, st.radius, _covered_span(chain, link),
                             _end_faces(chain, link))
        for blend in blends:
            try:
                build_surface(blend, blend.rows or st.continuity, st.tolerances, st.shortcuts,
                              st.method, Shape(st.tension))
            except Part.OCCError as exc:
                raise RoundError("OpenCASCADE could not build the blend (%s)" % (exc,),
                                 blend.name) from None
        extra, touch = self._miters()
        for i, blend in enumerate(blends):
            try:
                build_faces(blend, extra[i])
            except Part.OCCError as exc:
                raise RoundError("OpenCASCADE could not build the blend (%s)" % (exc,),
                                 blend.name) from None
        if st.setback:
            corners, points = setback_corners(solid_in, self.meetings, blends, st.continuity,
                                              st.tension)
            touch = touch + points
        else:
            # a G1 corner planned skewed (flat_ends.py) folds even where the G2 one,
            # between the same blends, does not (the tilted cylinder's)
            corners = [build_corner(m, blends, "G2" if m.skew is not None else st.continuity,
                                    st.tension)
                       for m in self.meetings if m.kind == "corner"]
        built = time.perf_counter()
        check_overlaps(solid_in, blends,
                       touch + [p for c in corners for p in c.meeting.ball.points])
        try:
            solid = assemble(solid_in, blends, corners)
        except RoundError as exc:
            raise explain_shared(solid_in, blends, exc) from None
        except Part.OCCError as exc:
            raise explain_shared(solid_in, blends, RoundError(
                "OpenCASCADE could not assemble the rounded faces (%s)" % (exc,))) from None
        assembled = time.perf_counter()
        worst = validate_result(solid, blends, corners, st.radius, st.continuity,
                                st.seam_samples) if st.validate else None
        return solid, {
            "time_build": built - start, "time_assemble": assembled - built,
            "time_validate": time.perf_counter() - assembled,
            "seams": worst, "samples": [p.report for b in blends for p in b.patches],
            "relax": [b.relax for b in blends], "corners": len(corners),
        }


    def _miters(self):
        """Cuts every blend gets from its miters ({blend index: [(edge, keep)]}) and the
        points where mitred blends' contact curves touch."""
        extra = {i: [] for i in range(len(self.blends))}
        touch = []
        for meeting in self.meetings:
            if meeting.kind != "miter":
                continue
            cut = miter_cut(meeting, self.blends, meeting.face_t)
            for e in meeting.ends:
                blend = self.blends[e.index]
                extra[e.index].append((cut.edge, keep_direction(blend, e.which, cut.edge)))
            touch.append(cut.point_t)
        return extra, touch


def _end_faces(chain, link):
    """The faces ``link``'s blend runs into at the chain's open ends."""
    if chain.closed:
        return []
    return [end.face for end, tip in zip(chain.ends, (chain.links[0], chain.links[-1]))
            if tip is link and end.kind == "face" and end.face is not None]


def _not_along(link, forbidden):
    """RoundError when ``link`` lies on one of the ``forbidden`` (edge, name) pairs."""
    middle = link.edge.valueAt(0.5 * sum(link.edge.ParameterRange))
    for edge, name in forbidden:
        if edge.distToShape(Part.Vertex(middle))[0] < 1e-7:
            raise RoundError("rounding the selected edges runs on along %s, which is not "
                             "selected (after the first blends it continues the chain "
                             "tangentially); select %s too" % (name, name), name)
