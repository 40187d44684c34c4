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
                       float(k2), a, a, -side / radius)


def hermite_quintic(ends, continuity):
    """(6, 3) Bezier control points of the closed-form section on v in [0, 1].

    G2: end curvatures are the faces' (so the blend is curvature continuous);
    G1: end curvatures are the ball's (a near-circular section, like a rolling
    ball fillet).  Tangential second derivatives are zero.
    """
    k1 = ends.k1 if continuity == "G2" else ends.ball_curvature
    k2 = ends.k2 if continuity == "G2" else ends.ball_curvature
    P = np.empty((6, 3))
    # s_v(0) = 5 (P1 - P0) = a1 d1 ;  s_vv(0) = 20 (P2 - 2 P1 + P0) = k1 a1^2 n1
    P[0] = ends.p1
    P[1] = ends.p1 + ends.a1 / 5.0 * ends.d1
    P[2] = 2.0 * P[1] - P[0] + k1 * ends.a1 ** 2 / 20.0 * ends.n1
    # at v = 1, s_v(1) = 5 (P5 - P4) = -a2 d2 ;  s_vv(1) = 20 (P5 - 2 P4 + P3)
    P[5] = ends.p2
    P[4] = ends.p2 + ends.a2 / 5.0 * ends.d2
    P[3] = 2.0 * P[4] - P[5] + k2 * ends.a2 ** 2 / 20.0 * ends.n2
    return P
