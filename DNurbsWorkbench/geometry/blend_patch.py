# SPDX-License-Identifier: GPL-3.0-or-later
"""The blend surface of one edge: sections sampled along the spine, adaptively.

u runs along the spine (the edge parameter t), v across from face 1 (v = 0) to
face 2 (v = 1).  Sections are sampled at parameters t_k; every row of section
control points is interpolated along t (degree 5), and samples are added where
the surface, checked half-way between samples against the exact faces, misses
the position / tangent-plane / curvature tolerances.

The checks of one pass run as one compiled call (``_dnurbs.blend_boundary_errors``)
when both faces are elementary surfaces (a C++ evaluator, OrientedSurface.analytic);
other faces, and samples at which a normal vanishes, take ``boundary_errors``.
"""

from dataclasses import dataclass, field
import itertools
import math

import numpy as np
import FreeCAD
import Part

from .. import solver
from .section import hermite_quintics
from .spline_interp import compress_knots, interpolate, interpolation_basis
from .vec3 import vec, cross

DEGREE_ALONG = 5
_flat = itertools.chain.from_iterable


@dataclass
class Tolerances:
    gap: float = 3e-8          # mm, blend boundary to face (a third of the 1e-7 mm limit)
    angle: float = 1e-7        # rad, blend normal to face normal
    curvature: float = 2e-4    # radius * |normal-curvature jump| (G2 only)
    max_samples: int = 400


@dataclass
class BlendPatch:
    """A blend surface and the data it was built from.

    surface : Part.BSplineSurface, u = spine parameter, v in [0, 1].
    params : (N,) sample parameters; ends : N SectionEnds.
    closed : periodic in u.  flipped : True when s_u x s_v points into the solid.
    """
    surface: object
    params: np.ndarray
    ends: list
    closed: bool
    flipped: bool = False
    report: dict = field(default_factory=dict)


def closed_form_net(ends, continuity):
    """Section nets (N, 6, 3) and v knots/mults of the closed-form quintic."""
    net = hermite_quintics(ends, continuity)
    return net, ([0.0, 1.0], [6, 6]), 5


def make_surface(basis, poles, v_knots, v_degree):
    """Part.BSplineSurface from along-t ``basis`` and poles (count, nv, 3)."""
    uk, um = basis.occ_knots()
    vk, vm = v_knots
    surf = Part.BSplineSurface()
    rows = [[FreeCAD.Vector(*p) for p in row] for row in poles]
    surf.buildFromPolesMultsKnots(rows, um, vm, uk, vk, basis.periodic, False,
                                  basis.degree, v_degree)
    return surf



def boundary_errors(surface, t, sides, continuity, radius, section=None):
    """(gap, angle, r_dk) of the surface's two boundaries at u = t against the faces.

    sides : (surface 1, surface 2, curvature 1, curvature 2) from the source.
    section : the SectionEnds at t, whose contacts start the projections.
    The foot point on each face is found by projection (as an independent checker
    would), started at the section's contact or else at the face's previous foot
    (``OrientedSurface.foot``: Newton's method, OpenCASCADE's projection where
    that start fails); the blend's curvature is taken across its boundary
    isoline.  (FreeCAD vectors and floats: this runs for every sample of every
    blend.)
    """
    worst = [0.0, 0.0, 0.0]
    surf1, surf2, curv1, curv2 = sides
    nears = (section.uv1, section.uv2) if section is not None else (None, None)
    for v, face, curv, near in ((0.0, surf1, curv1, nears[0]), (1.0, surf2, curv2, nears[1])):
        x = surface.value(t, v)
        reach = None
        if near is None and face.last_foot is not None and not face.unbounded:
            # no contact uv (turned sections of a rim): start from the previous
            # sample's foot; the blend boundary lies on the face to the gap, so
            # a foot farther than a fraction of the radius is not the nearest one
            near, reach = face.last_foot, 0.01 * radius
        uf, vf, foot, fu, fv = face.foot(x, near=near, reach=reach)
        n_face = fu.cross(fv)
        n_face.normalize()
        n_face = n_face * face.sign
        su, sv = surface.getDN(t, v, 1, 0), surface.getDN(t, v, 0, 1)
        n_b = su.cross(sv)
        n_b.normalize()
        if n_b.dot(n_face) < 0:
            n_b = n_b * -1.0
        worst[0] = max(worst[0], x.distanceToPoint(foot))
        worst[1] = max(worst[1], math.atan2(n_b.cross(n_face).Length, n_b.dot(n_face)))
        if continuity == "G2":
            across = n_face.cross(su)
            across.normalize()
            k_face = curv((uf, vf), foot, across)
            k_blend = _surface_curvature(surface, t, v, across, n_b, su, sv)
            worst[2] = max(worst[2], radius * abs(k_face - k_blend))
    return worst


@dataclass
class BlendSpline:
    """A blend surface as the non-rational B-spline arrays the compiled checks take.

    poles : (nu, nv, 3); u_knots : solver convention (full vector, or the n + 1 flat
    knots of one period when u_periodic); v_knots : full vector.
    """
    poles: np.ndarray
    u_knots: list
    u_degree: int
    u_periodic: bool
    v_knots: list
    v_degree: int


def _expand(values, mults):
    return [float(k) for k, m in zip(values, mults) for _ in range(m)]


def spline_of_basis(basis, poles, v_knots, v_degree):
    """BlendSpline of ``make_surface(basis, poles, v_knots, v_degree)``."""
    p = basis.degree
    knots = basis.knots[p:p + basis.count + 1] if basis.periodic else basis.knots
    return BlendSpline(np.asarray(poles, dtype=float), [float(k) for k in knots], p,
                       bool(basis.periodic), _expand(*v_knots), v_degree)


def spline_of_net(net, joined, v_occ, v_degree):
    """BlendSpline of ``surface_from_net(net, joined, v_occ, v_degree)``."""
    return BlendSpline(np.asarray(net, dtype=float), list(joined["knots"]), joined["degree"],
                       bool(joined["periodic"]), _expand(*v_occ), v_degree)


def spline_of_surface(surface):
    """BlendSpline read off a Part.BSplineSurface, or None when it is rational or
    periodic in v (not a blend surface)."""
    if surface.isURational() or surface.isVRational() or surface.isVPeriodic():
        return None
    nu, nv = surface.NbUPoles, surface.NbVPoles
    # each FreeCAD.Vector iterates as (x, y, z): the fastest way to an array
    poles = np.fromiter(_flat(_flat(surface.getPoles())),
                        dtype=float, count=3 * nu * nv).reshape(nu, nv, 3)
    values, mults = surface.getUKnots(), surface.getUMultiplicities()
    periodic = surface.isUPeriodic()
    # a periodic direction: the flat knots of one period, t_n = t_0 + T (solver.py)
    u_knots = (_expand(values[:-1], mults[:-1]) + [float(values[-1])] if periodic
               else _expand(values, mults))
    return BlendSpline(poles, u_knots, surface.UDegree, periodic,
                       _expand(surface.getVKnots(), surface.getVMultiplicities()),
                       surface.VDegree)


def _curvature_offset(source):
    """What the sides' curvature functions add to the faces' normal curvature
    (ChainSource.ball_offset; a RevolvedSource's is its base's), or None."""
    for s in (source, getattr(source, "base", None)):
        offset = getattr(s, "ball_offset", None)
        if offset is not None:
            return float(offset)
    return None


def _compiled_errors(spline, ts, sides, continuity, radius, source):
    """(errors (m, 3), ok (m,)) of the compiled checks at ``ts``, or None when a face
    is not elementary, the module is not built or the surface is not a BlendSpline."""
    if spline is None or not ts:
        return None
    faces = [getattr(s, "analytic", None) for s in sides[:2]]
    offset = _curvature_offset(source)
    if faces[0] is None or faces[1] is None or offset is None:
        return None
    return solver._core().blend_boundary_errors(
        spline.poles, spline.u_knots, spline.u_degree, spline.u_periodic, spline.v_knots,
        spline.v_degree, ts, faces[0], faces[1], offset, float(radius), continuity == "G2")


def midpoint_checks(surface, spline, ts, source, link, continuity):
    """[(gap, angle, r_dk)] of ``surface`` at every t of ``ts`` (``boundary_errors``).

    spline : the BlendSpline of ``surface`` (None: every check in Python).
    The section at every t is made first, as the checks always did (its contact
    starts the Python projections; a ball that cannot roll there still refuses).
    """
    found = _compiled_errors(spline, ts, source.sides(ts[0], link), continuity,
                             source.radius, source) if ts else None
    out = []
    for k, tm in enumerate(ts):
        section = source.section(tm, link)
        if found is not None and found[1][k]:
            out.append([float(e) for e in found[0][k]])
        else:
            out.append(boundary_errors(surface, tm, source.sides(tm, link), continuity,
                                       source.radius, section))
    return out


def _surface_curvature(surface, u, v, direction, normal, su, sv):
    """Normal curvature of ``surface`` at (u, v) along the tangent ``direction``
    (FreeCAD vectors), signed by ``normal``; su, sv: its first derivatives there."""
    e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
    p, q = su.dot(direction), sv.dot(direction)
    det = e * g - f * f
    a, b = (g * p - f * q) / det, (e * q - f * p) / det
    second = (a * a * surface.getDN(u, v, 2, 0).dot(normal)
              + 2 * a * b * surface.getDN(u, v, 1, 1).dot(normal)
              + b * b * surface.getDN(u, v, 0, 2).dot(normal))
    return second / (a * a * e + 2 * a * b * f + b * b * g)


def build_patch(source, link, t_lo, t_hi, periodic=False, continuity="G2", tol=None,
                net_builder=closed_form_net, initial=8, params=None):
    """Adaptively sampled BlendPatch over [t_lo, t_hi] of the chain parameter.

    source : ChainSource (section(s, link) -> SectionEnds, sides(s, link)).
    link : index of the chain link whose faces the sections use.
    periodic : [t_lo, t_hi) is one period of a closed single-edge chain.
    net_builder(ends, continuity) turns SectionEnds into section control nets:
    (nets (N, nv, 3), (v knots, v mults), v degree).
    Raises ContactFailure when the ball cannot roll somewhere.
    """
    tol = tol or Tolerances()
    count = max(initial, DEGREE_ALONG + 1)
    uniform = params is None                 # free to re-sample the whole range
    if params is not None:
        params = sorted(float(t) for t in params)
    elif periodic:
        params = list(t_lo + (t_hi - t_lo) * np.arange(count) / count)
    else:
        params = list(np.linspace(t_lo, t_hi, count))
    radius = source.radius
    while True:
        ends = [source.section(t, link) for t in params]
        nets, v_knots, v_degree = net_builder(ends, continuity)
        basis = interpolation_basis(params, DEGREE_ALONG, periodic, t_hi - t_lo)
        poles = interpolate(basis, params, nets)
        surface = make_surface(basis, poles, v_knots, v_degree)
        bounded = params + ([t_hi] if periodic else [])
        new, worst = [], [0.0, 0.0, 0.0]
        mids = [0.5 * (a + b) for a, b in zip(bounded[:-1], bounded[1:])]
        spline = spline_of_basis(basis, poles, v_knots, v_degree)
        for tm, errs in zip(mids, midpoint_checks(surface, spline, mids, source, link,
                                                  continuity)):
            worst = [max(w, e) for w, e in zip(worst, errs)]
            if errs[0] > tol.gap or errs[1] > tol.angle or errs[2] > tol.curvature:
                new.append(tm)
        if not new:
            break
        if uniform and len(new) > 0.75 * (len(bounded) - 1):
            # too coarse nearly everywhere: the interpolation error falls like h^6,
            # so jump to the uniform count that should do, instead of halving again
            ratio = max(worst[0] / tol.gap, worst[1] / tol.angle,
                        worst[2] / tol.curvature if continuity == "G2" else 0.0)
            count = int(math.ceil(1.15 * len(params) * ratio ** (1.0 / 6.0)))
            if count > 2 * len(params) and count <= tol.max_samples:
                params = (list(t_lo + (t_hi - t_lo) * np.arange(count) / count) if periodic
                          else list(np.linspace(t_lo, t_hi, count)))
                continue
        if len(params) + len(new) > tol.max_samples:
            raise ArithmeticError("blend needs more than %d sections (worst gap %.2g mm, "
                                  "angle %.2g rad, r*dk %.2g)" % ((tol.max_samples,) + tuple(worst)))
        params = sorted(params + new)
    e0 = ends[0]
    su = vec(surface.getDN(params[0], 0.0, 1, 0))
    sv = vec(surface.getDN(params[0], 0.0, 0, 1))
    flipped = bool(cross(su, sv).dot(e0.n1) < 0)
    report = {"samples": len(params), "gap": worst[0], "angle": worst[1], "r_dk": worst[2]}
    patch = BlendPatch(surface, np.array(params), ends, periodic, flipped, report)
    patch.basis, patch.poles, patch.v_knots, patch.v_degree = basis, poles, v_knots, v_degree
    patch.link, patch.range = link, (t_lo, t_hi)
    return patch


def midpoint_errors(surface, patch, source, continuity, spline=None):
    """[(t_mid, (gap, angle, r_dk))] half-way between the patch's samples on ``surface``.

    spline : ``surface``'s BlendSpline (``spline_of_net``) when the caller has it;
        else it is read off ``surface``.
    """
    params = list(patch.params) + ([patch.range[1]] if patch.closed else [])
    mids = [0.5 * (a + b) for a, b in zip(params[:-1], params[1:])]
    if spline is None and mids and _compiled_errors_possible(source, patch.link, mids[0]):
        spline = spline_of_surface(surface)
    return list(zip(mids, midpoint_checks(surface, spline, mids, source, patch.link,
                                          continuity)))


def _compiled_errors_possible(source, link, t):
    """True when both faces have a C++ evaluator (worth reading a spline for)."""
    return all(getattr(s, "analytic", None) is not None for s in source.sides(t, link)[:2])


def orientation_flipped(surface, patch):
    """True when s_u x s_v of ``surface`` points into the solid at the patch's start."""
    e0 = patch.ends[0]
    t0 = float(patch.params[0])
    su = vec(surface.getDN(t0, 0.0, 1, 0))
    sv = vec(surface.getDN(t0, 0.0, 0, 1))
    return bool(cross(su, sv).dot(e0.n1) < 0)


def joined_basis(patches, closed=False):
    """The along-u basis of ``patches`` joined end to end with C0 joints.

    closed : the last patch ends where the first begins (a closed chain of
        several edges): the joined basis is periodic, every joint (the start
        included) a knot of multiplicity ``degree``.
    Returns a dict: ``knots`` (solver convention: the full vector, or the flat
    knots of one period), ``occ`` ((knots, mults) for OpenCASCADE), ``degree``,
    ``periodic``, ``count`` and ``offsets`` (joined index of each patch's first pole).
    """
    first = patches[0].basis
    p = first.degree
    if len(patches) == 1:
        b = first
        solver_knots = list(b.knots[p:p + b.count + 1]) if b.periodic else list(b.knots)
        return {"knots": solver_knots, "occ": b.occ_knots(), "degree": p,
                "periodic": b.periodic, "count": b.count, "offsets": [0]}
    offsets, count = [], 0
    for patch in patches:
        offsets.append(count)
        count += patch.basis.count - 1
    if closed:
        knots = []
        for patch in patches:
            knots.extend(patch.basis.knots[1:-(p + 1)])     # s_m p times, then the inner knots
        knots.append(float(patches[-1].basis.knots[-1]))      # the start of the next period
    else:
        count += 1
        knots = list(first.knots[:-1])                        # the joint keeps multiplicity p
        for i, patch in enumerate(patches[1:]):
            tail = list(patch.basis.knots[p + 1:])
            knots.extend(tail if i == len(patches) - 2 else tail[:-1])
    values, mults = compress_knots(knots)
    if closed:
        mults[-1] = mults[0]
    return {"knots": [float(k) for k in knots], "occ": (values, mults), "degree": p,
            "periodic": bool(closed), "count": count, "offsets": offsets}


def joined_net(blocks, closed):
    """Concatenate per-patch nets (count_m, nv, 3) sharing their joint rows."""
    rows = [blocks[0]] + [b[1:] for b in blocks[1:]]
    net = np.concatenate(rows, axis=0)
    return net[:-1] if closed else net


def surface_from_net(net, joined, v_occ, v_degree):
    """Part.BSplineSurface from a net (count, nv, 3) on the joined basis."""
    uk, um = joined["occ"]
    vk, vm = v_occ
    surf = Part.BSplineSurface()
    rows = [[FreeCAD.Vector(*p) for p in row] for row in net]
    surf.buildFromPolesMultsKnots(rows, um, vm, uk, vk, joined["periodic"], False,
                                  joined["degree"], v_degree)
    return surf


def join_patches(patches):
    """One Part.BSplineSurface from clamped patches that meet end to start (C0 joints).

    The joint rows of consecutive patches hold the same section, so the shared
    pole row is kept once and the joint knot gets multiplicity ``degree``.
    """
    if len(patches) == 1:
        return patches[0].surface
    degree = patches[0].basis.degree
    poles = [patches[0].poles]
    knots, mults = patches[0].basis.occ_knots()
    knots, mults = list(knots), list(mults)
    for patch in patches[1:]:
        poles.append(patch.poles[1:])
        k, m = patch.basis.occ_knots()
        mults[-1] = degree
        knots.extend(k[1:])
        mults.extend(m[1:])
    net = np.concatenate(poles, axis=0)
    surf = Part.BSplineSurface()
    rows = [[FreeCAD.Vector(*p) for p in row] for row in net]
    vk, vm = patches[0].v_knots
    surf.buildFromPolesMultsKnots(rows, mults, vm, knots, vk, False, False, degree,
                                  patches[0].v_degree)
    return surf
