# SPDX-License-Identifier: GPL-3.0-or-later
"""Boundary data of one blend cross-section, and its closed-form quintic.

Across the blend (parameter v in [0, 1], v = 0 on face 1) a clamped degree-q
section with first knots t_{q+1}, t_{q+2} obeys (rounding notes):

    s_v(0)  = q / t_{q+1} (P1 - P0)
    s_vv(0) = q (q - 1) / t_{q+1} [(P2 - P1) / t_{q+2} - (P1 - P0) / t_{q+1}]

G1 with face 1: P0 at the contact point, P1 - P0 tangent to the face.  G2: also
n . s_vv(0) = kappa(s_v) |s_v|^2, kappa the face's normal curvature in the
direction s_v (Pegna-Wolter linkage curve theorem: one transversal direction is
enough).  ``SectionEnds`` holds these data for both ends; ``hermite_quintic``
is the fully determined single-span quintic (zero tangential second derivative),
used as the initial net that the D-NURBS relaxation starts from.
"""

from dataclasses import dataclass

import numpy as np
from .vec3 import norm, angle


@dataclass
class SectionEnds:
    """Boundary data at both ends of a section; vectors (3,), scalars float.

    d1 : unit tangent of face 1 at p1, across the contact curve, toward face 2.
    d2 : unit tangent of face 2 at p2, across the contact curve, toward face 1.
    k1, k2 : normal curvatures of the faces in d1, d2 (outward normals), 1/mm.
    a1, a2 : |s_v| at v = 0 and v = 1 (mm per unit v): the shape control.
    """
    p1: np.ndarray
    n1: np.ndarray
    d1: np.ndarray
    k1: float
    p2: np.ndarray
    n2: np.ndarray
    d2: np.ndarray
    k2: float
    a1: float
    a2: float
    ball_curvature: float   # signed curvature of the rolling-ball arc (outward normal)
    uv1: tuple = None       # the contact points' face parameters, when known
    uv2: tuple = None


def _across(p_from, p_to, normal):
    chord = p_to - p_from
    d = chord - chord.dot(normal) * normal
    return d / norm(d)


def section_ends(contact, curvature1, curvature2, radius, side, fullness):
    """SectionEnds from a BallContact.

    curvature1, curvature2 : callables (uv (2,), point (3,), direction (3,)) -> the
        normal curvature the blend must match on that side (the face's own, or a
        mix of two faces' near a chain joint).
    The tangent magnitudes are ``fullness`` times the length of the ball's arc
    between the contact points, r * angle(n1, n2).
    """
    d1 = _across(contact.p1, contact.p2, contact.n1)
    d2 = _across(contact.p2, contact.p1, contact.n2)
    k1 = curvature1(contact.uv1, contact.p1, d1)
    k2 = curvature2(contact.uv2, contact.p2, d2)
    arc = angle(contact.n1, contact.n2)
    a = fullness * radius * arc
    return SectionEnds(contact.p1, contact.n1, d1, float(k1), contact.p2, contact.n2, d2,
                       float(k2), a, a, -side / radius, tuple(contact.uv1), tuple(contact.uv2))


def hermite_quintic(ends, continuity):
    """(6, 3) Bezier control points of the closed-form section on v in [0, 1].

    G2: end curvatures are the faces' (so the blend is curvature continuous);
    G1: end curvatures are the ball's (a near-circular section, like a rolling
    ball fillet).  Tangential second derivatives are zero.
    """
    return hermite_quintics([ends], continuity)[0]


def hermite_quintics(ends_list, continuity):
    """(N, 6, 3): ``hermite_quintic`` of every SectionEnds in ``ends_list`` at once
    (the same arithmetic, element by element, on stacked arrays: the blends build
    every sample's section again on each refinement pass)."""
    def rows(name):
        return np.array([getattr(e, name) for e in ends_list], dtype=float)

    def column(name):
        return rows(name)[:, None]

    a1, a2 = column("a1"), column("a2")
    # squared by Python's float power, as hermite_quintic did before (numpy squares
    # by x * x, which differs from pow in the last bit now and then)
    a1_sq = np.array([e.a1 ** 2 for e in ends_list], dtype=float)[:, None]
    a2_sq = np.array([e.a2 ** 2 for e in ends_list], dtype=float)[:, None]
    if continuity == "G2":
        k1, k2 = column("k1"), column("k2")
    else:
        k1 = k2 = column("ball_curvature")
    p1, p2 = rows("p1"), rows("p2")
    P = np.empty((len(ends_list), 6, 3))
    # s_v(0) = 5 (P1 - P0) = a1 d1 ;  s_vv(0) = 20 (P2 - 2 P1 + P0) = k1 a1^2 n1
    P[:, 0] = p1
    P[:, 1] = p1 + a1 / 5.0 * rows("d1")
    P[:, 2] = 2.0 * P[:, 1] - P[:, 0] + k1 * a1_sq / 20.0 * rows("n1")
    # at v = 1, s_v(1) = 5 (P5 - P4) = -a2 d2 ;  s_vv(1) = 20 (P5 - 2 P4 + P3)
    P[:, 5] = p2
    P[:, 4] = p2 + a2 / 5.0 * rows("d2")
    P[:, 3] = 2.0 * P[:, 4] - P[:, 5] + k2 * a2_sq / 20.0 * rows("n2")
    return P
