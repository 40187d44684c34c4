# SPDX-License-Identifier: GPL-3.0-or-later
"""The blend surface of one edge: sections sampled along the spine, adaptively.

u runs along the spine (the edge parameter t), v across from face 1 (v = 0) to
face 2 (v = 1).  Sections are sampled at parameters t_k; every row of section
control points is interpolated along t (degree 5), and samples are added where
the surface, checked half-way between samples against the exact faces, misses
the position / tangent-plane / curvature tolerances.
"""

from dataclasses import dataclass, field
import math

import numpy as np
import FreeCAD
import Part

from .section import hermite_quintic, section_ends
from .spline_interp import interpolate, interpolation_basis

DEGREE_ALONG = 5


@dataclass
class Tolerances:
    gap: float = 1e-8          # mm, blend boundary to face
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
    net = np.array([hermite_quintic(e, continuity) for e in ends])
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


def _vec(v):
    return np.array((v.x, v.y, v.z), dtype=float)


def boundary_errors(surface, t, ends, s1, s2, continuity, radius):
    """(gap, angle, r_dk) of the surface's two boundaries at u = t against the faces.

    The foot point on each face is found by projection (as an independent checker
    would); the blend's curvature is taken across its boundary isoline.
    """
    worst = [0.0, 0.0, 0.0]
    for v, surf_face, end_point in ((0.0, s1, ends.p1), (1.0, s2, ends.p2)):
        x = _vec(surface.value(t, v))
        uf, vf = surf_face.parameter(x)
        foot = surf_face.value(uf, vf)
        n_face = surf_face.normal(uf, vf)
        su = _vec(surface.getDN(t, v, 1, 0))
        sv = _vec(surface.getDN(t, v, 0, 1))
        n_b = np.cross(su, sv)
        n_b /= np.linalg.norm(n_b)
        if n_b.dot(n_face) < 0:
            n_b = -n_b
        worst[0] = max(worst[0], float(np.linalg.norm(x - foot)))
        worst[1] = max(worst[1], math.atan2(np.linalg.norm(np.cross(n_b, n_face)),
                                            float(n_b.dot(n_face))))
        if continuity == "G2":
            across = np.cross(n_face, su)
            across /= np.linalg.norm(across)
            k_face = surf_face.normal_curvature(uf, vf, across)
            k_blend = _surface_curvature(surface, t, v, across, n_b)
            worst[2] = max(worst[2], radius * abs(k_face - k_blend))
    return worst


def _surface_curvature(surface, u, v, direction, normal):
    su = _vec(surface.getDN(u, v, 1, 0))
    sv = _vec(surface.getDN(u, v, 0, 1))
    metric = np.array([[su.dot(su), su.dot(sv)], [su.dot(sv), sv.dot(sv)]])
    a, b = np.linalg.solve(metric, np.array([su.dot(direction), sv.dot(direction)]))
    second = (a * a * _vec(surface.getDN(u, v, 2, 0)).dot(normal)
              + 2 * a * b * _vec(surface.getDN(u, v, 1, 1)).dot(normal)
              + b * b * _vec(surface.getDN(u, v, 0, 2)).dot(normal))
    return second / (a * a * metric[0, 0] + 2 * a * b * metric[0, 1] + b * b * metric[1, 1])


def build_patch(spine, t_lo, t_hi, continuity="G2", fullness=0.9, tol=None,
                net_builder=closed_form_net, initial=8):
    """Adaptively sampled BlendPatch of ``spine`` over [t_lo, t_hi].

    For a closed spine [t_lo, t_hi) is one period.  ``net_builder(ends,
    continuity)`` turns SectionEnds into section control nets; it returns
    (nets (N, nv, 3), (v knots, v mults), v degree).
    Raises ContactFailure (from the spine) when the ball cannot roll somewhere.
    """
    tol = tol or Tolerances()
    closed = spine.closed
    count = max(initial, DEGREE_ALONG + 1)
    if closed:
        params = list(t_lo + (t_hi - t_lo) * np.arange(count) / count)
    else:
        params = list(np.linspace(t_lo, t_hi, count))
    cache = {}

    def ends_at(t):
        if t not in cache:
            ball = spine.contact(t)
            cache[t] = section_ends(ball, spine.s1, spine.s2, spine.radius, spine.side,
                                    fullness)
        return cache[t]

    while True:
        ends = [ends_at(t) for t in params]
        nets, v_knots, v_degree = net_builder(ends, continuity)
        basis = interpolation_basis(params, DEGREE_ALONG, closed, t_hi - t_lo)
        poles = interpolate(basis, params, nets)
        surface = make_surface(basis, poles, v_knots, v_degree)
        bounded = params + ([t_hi] if closed else [])
        new, worst = [], [0.0, 0.0, 0.0]
        for a, b in zip(bounded[:-1], bounded[1:]):
            tm = 0.5 * (a + b)
            errs = boundary_errors(surface, tm, ends_at(tm), spine.s1, spine.s2,
                                   continuity, spine.radius)
            worst = [max(w, e) for w, e in zip(worst, errs)]
            if errs[0] > tol.gap or errs[1] > tol.angle or errs[2] > tol.curvature:
                new.append(tm)
        if not new:
            break
        if len(params) + len(new) > tol.max_samples:
            raise ArithmeticError("blend needs more than %d sections (worst gap %.2g mm, "
                                  "angle %.2g rad, r*dk %.2g)" % ((tol.max_samples,) + tuple(worst)))
        params = sorted(params + new)
    e0 = ends[0]
    su = _vec(surface.getDN(params[0], 0.0, 1, 0))
    sv = _vec(surface.getDN(params[0], 0.0, 0, 1))
    flipped = bool(np.cross(su, sv).dot(e0.n1) < 0)
    report = {"samples": len(params), "gap": worst[0], "angle": worst[1], "r_dk": worst[2]}
    return BlendPatch(surface, np.array(params), ends, closed, flipped, report)
