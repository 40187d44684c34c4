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
import time

import Part

from .assembly import assemble, check_overlaps, explain_shared
from .blend_faces import build_faces, build_surface
from .blend_patch import Tolerances
from .chain import ChainSource, build_chain
from .dnurbs_blend import Shape, section_basis
from .errors import RoundError
from .round_checks import (check_arguments, check_edge_shape, check_shared_vertices,
                           radius_limit)
from .topology import element_index, resolve_edges
from .validation import validate as validate_result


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
    radius = check_arguments(shape, radius, continuity)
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
    check_shared_vertices(solid_in, chains)
    blends = []
    for chain in chains:
        for link in chain.links:
            check_edge_shape(link)
            radius_limit(link, radius)
        blend = ChainBlend(chain)
        blend.vb = section_basis(options.get("poles_across", 8))
        blend.source = ChainSource(chain, radius, fullness, continuity)
        blends.append(blend)
    for blend in blends:
        try:
            build_surface(blend, continuity, tol, options.get("shortcuts", True),
                           method, Shape(tension))
            build_faces(blend)
        except Part.OCCError as exc:
            raise RoundError("OpenCASCADE could not build the blend (%s)" % (exc,),
                             blend.name) from None
    built = time.perf_counter()
    check_overlaps(solid_in, blends)
    try:
        solid = assemble(solid_in, blends)
    except RoundError as exc:
        raise explain_shared(solid_in, blends, exc) from None
    except Part.OCCError as exc:
        raise explain_shared(solid_in, blends, RoundError(
            "OpenCASCADE could not assemble the rounded faces (%s)" % (exc,))) from None
    assembled = time.perf_counter()
    worst = validate_result(solid, blends, radius, continuity, seam_samples) if validate else None
    if report is not None:
        report.update({
            "time_build": built - start, "time_assemble": assembled - built,
            "time_validate": time.perf_counter() - assembled,
            "seams": worst, "samples": [p.report for b in blends for p in b.patches],
            "relax": [b.relax for b in blends],
        })
    return solid
