# SPDX-License-Identifier: GPL-3.0-or-later
"""Blend ends that a skewed G2 corner patch can continue.

At a corner point P the corner patch C meets two blends B1, B2 that touch the
same face F there, each across the blend's end section (tangents t1, t2 at P).
Write every surface near P as a graph over F's tangent plane: two graphs that
are G2 to each other along a curve differ by the cube of the distance to that
curve times a smooth function.  So C - B1 lies in the ideal (X^3) and C - B2 in
(Y^3), X and Y vanishing on the two end sections, and B2 - B1 must lie in
(X^3, Y^3): its Taylor coefficients of X^2 Y, X Y^2 and X^2 Y^2 must vanish.

Each blend is G2 to F along its contact curve c_i: B_i - F = psi_i^3 k_i, psi_i
vanishing on c_i.  Where the corner is square (t1 along c2, t2 along c1: a box)
psi_1 is a power of Y and psi_2 of X to the orders that matter, and nothing is
asked of the blends.  Where it is skewed, psi_i mixes X and Y, and

* the cubic coefficients ask k_1(P) = k_2(P) = 0: each blend's cubic term
  across its contact (the derivative of its section's curvature there) must be
  the face's at P -- two equations in two unknowns, no other solution;
* the quartic coefficient asks D_t1^2 D_t2^2 (B1 - B2) = 0 at P; each blend is
  held to D_t1^2 D_t2^2 (B_i - F) = 0, one row that mixes the section's quartic
  term with the change of its cubic term along the edge.

Only the end sections are held so; along the rest of the edge the blend stays
the G2 blend it was (its free rows, those the relaxation leaves to the energy,
carry the change).  On a plane the rows are linear in the net: with d the
height n . (B - P) in the blend's parameters (s, v), G2 gives d = (v - v_c)^3 m
near the contact v_c, and the rows are

    d_vvv = 0,     2 sigma_s d_svvv + sigma_v d_vvvv = 0,

with t_other = sigma_s B_s + sigma_v B_v the other blend's section tangent.  On a
curved face the rows involve the face's own third and fourth order terms; that
is not built (such a corner is refused in G2, naming the vertex and the face).
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import BSpline

from .errors import RoundError
from .topology import element_index
from .vec3 import norm

# degrees: corners squarer than this need nothing (a box's are square to round-off)
SQUARE_TOL = 1e-6
# with eight poles across the fourth from one side is the fifth from the other: the
# rows of both sides would hold it, and the end section would run flat to the
# middle (at the corpus apexes the removed volume fell to 0.66-1.03 of Part
# Fillet's, against 0.83-1.11 with ten)
FLAT_POLES_ACROSS = 10
# contacts this close (mm) are one
SAME_POINT = 1e-6


@dataclass
class FlatEnd:
    """An end section (chain parameter s) of a blend that skewed corners continue.

    sides : {v (0.0 or 1.0): (unit face normal (3,), [the other blends' section
    tangents at that contact (3,)])}, only for the skewed contacts.
    """
    s: float
    sides: dict = field(default_factory=dict)


def _basis_derivatives(knots, degree, x, orders):
    """{order: (n,) values of every basis function's derivative at x}."""
    t = np.asarray(knots, dtype=float)
    n = len(t) - degree - 1
    out = {k: np.zeros(n) for k in orders}
    for i in range(n):
        if not t[i] <= x <= t[i + degree + 1]:
            continue
        c = np.zeros(n)
        c[i] = 1.0
        spline = BSpline(t, c, degree, extrapolate=True)
        for k in orders:
            out[k][i] = float(spline(x, nu=k))
    return out


def _independent(directions, B_s, B_v):
    """(sigma_s, sigma_v) of each direction in the blend's (B_s, B_v), parallel ones
    dropped."""
    frame = np.column_stack((B_s, B_v))
    out = []
    for d in directions:
        sigma = np.linalg.lstsq(frame, np.asarray(d, dtype=float), rcond=None)[0]
        sigma /= norm(sigma)
        if all(abs(sigma[0] * o[1] - sigma[1] * o[0]) > 1e-9 for o in out):
            out.append(sigma)
    return out


def _row_weights(v, directions, along, across, net):
    """[(count, nv) weights w with sum w_ij (n . P_ij) = 0]: the rows at one contact."""
    rows = [np.outer(along[0], across[v][3])]                        # d_vvv
    B_s = along[1] @ net[:, 0 if v == 0.0 else -1]
    B_v = np.einsum("i,j,ijc->c", along[0], across[v][1], net)
    sigmas = _independent(directions, B_s, B_v)
    if len(sigmas) == 1:
        (s_s, s_v), = sigmas
        rows.append(2.0 * s_s * np.outer(along[1], across[v][3])
                    + s_v * np.outer(along[0], across[v][4]))
    else:
        # two corners share the contact (an apex's crossing of no length): both
        # mixed rows together are the whole fourth-order contact
        rows.append(np.outer(along[1], across[v][3]))
        rows.append(np.outer(along[0], across[v][4]))
    return rows


def flat_rows(flats, joined, v_knots, v_degree, net, held):
    """(A, b) rows A p + b = 0 in the solver's layout (4 dofs per pole) on the free
    poles of ``net`` (count, nv, 3) that hold the FlatEnds (module docstring).
    Each row is scaled to a unit norm (the derivatives across are large numbers)."""
    count, nv = net.shape[:2]
    if joined["periodic"]:
        raise ValueError("flat ends on a closed blend")
    held = sorted(set(held))
    free = [j for j in range(nv) if j not in held]
    across = {v: _basis_derivatives(v_knots, v_degree, v, (0, 1, 3, 4)) for v in (0.0, 1.0)}
    row, col, val, rhs = [], [], [], []
    for flat in flats:
        along = _basis_derivatives(joined["knots"], joined["degree"], flat.s, (0, 1))
        for v, (normal, directions) in sorted(flat.sides.items()):
            n = np.asarray(normal, dtype=float)
            heights = net @ n                                        # (count, nv)
            for weights in _row_weights(v, directions, along, across, net):
                size = np.sqrt((weights[:, free] ** 2).sum())
                if size == 0.0:
                    raise ValueError("a flat end outside the blend's free rows")
                r = len(rhs)
                for i, j in zip(*np.nonzero(weights[:, free])):
                    for c in range(3):
                        row.append(r)
                        col.append(4 * (i * nv + free[j]) + c)
                        val.append(weights[i, free[j]] * n[c] / size)
                rhs.append(float((weights[:, held] * heights[:, held]).sum()) / size)
    return (sp.coo_matrix((val, (row, col)), shape=(len(rhs), 4 * count * nv)),
            np.array(rhs, dtype=float))


def flat_section_basis(poles_across):
    """The v basis of a blend with flat ends: at least FLAT_POLES_ACROSS poles, so that
    the poles the flat rows hold (the fourth from each side) are not the ones the
    other side holds too."""
    from .dnurbs_blend import section_basis
    return section_basis(max(poles_across, FLAT_POLES_ACROSS))


def _face_name(shape, face):
    return "Face%d" % (element_index(shape, face, "Faces") + 1)


def _is_plane(face):
    return type(face.Surface).__name__ == "Plane"


def _end_link_index(chain, which):
    return 0 if which == 0 else len(chain.links) - 1


def _contacts(meeting, chains, sources):
    """[(face index, [(chain index, s, v, normal, section tangent)])]: the end sections
    leaving each of the corner ball's contacts."""
    out = []
    for k, point in enumerate(meeting.ball.points):
        leaving = []
        for e in meeting.ends:
            chain = chains[e.index]
            s = float(chain.ends[e.which].s_cut)
            ends = sources[e.index].section(s, _end_link_index(chain, e.which))
            for v, p, n, d in ((0.0, ends.p1, ends.n1, ends.d1), (1.0, ends.p2, ends.n2, ends.d2)):
                if norm(np.asarray(p) - np.asarray(point)) < SAME_POINT:
                    leaving.append((e.index, s, v, np.asarray(n), np.asarray(d)))
        out.append((k, leaving))
    return out


def _angle(a, b, signed=False):
    cos = float(a.dot(b)) / (norm(a) * norm(b))
    return float(np.degrees(np.arccos(np.clip(cos if signed else abs(cos), -1.0, 1.0))))


def plan_skewed_corners(shape, corners, chains, sources):
    """{chain index: [FlatEnd]} for the G2 ``corners`` (meetings of kind "corner",
    cut, ball set) whose end sections meet skewed; RoundError naming the vertex
    where such a contact lies on a face that is not planar.

    The corner patch collapses at one contact, c_A, where the rows ask nothing of
    the blends; a corner skewed only where it would collapse anyway is built as
    before (a quarter cylinder's rim corner).  Any other skewed corner collapses at
    its widest contact (there the reparametrizations fold least) and is marked
    (``meeting.collapse``, the face index, and ``meeting.skew``, the angles in
    degrees) for corner_faces.py.  Its blends get flat ends at its skewed contacts:
    at c_A too when another contact is skewed (an apex's corners), since blends
    with cubic terms across there bend the patch sharply round its collapsed point
    (largest curvature x r 43 instead of 20 on the hexagonal apex); a corner skewed
    only at c_A (a wedge's, a parallelogram prism's) needs none.
    """
    out = {}
    for meeting in corners:
        contacts = _contacts(meeting, chains, sources)
        if any(len(leaving) != 2 for _, leaving in contacts):
            continue
        angles = [_angle(leaving[0][4], leaving[1][4]) for _, leaving in contacts]
        skewed = [k for k, a in enumerate(angles) if abs(a - 90.0) > SQUARE_TOL]
        planes = [k for k, f in enumerate(meeting.faces) if _is_plane(f)]
        if not skewed or skewed == [planes[0] if planes else 0]:
            continue
        wide = [_angle(leaving[0][4], leaving[1][4], signed=True) for _, leaving in contacts]
        meeting.collapse = max(planes or range(3), key=lambda k: wide[k])
        meeting.skew = angles
        for k in skewed:
            if k == meeting.collapse and len(skewed) == 1:
                continue
            if not _is_plane(meeting.faces[k]):
                raise RoundError("the blends' end sections meet at %.1f degrees on %s, which is "
                                 "not planar; a curvature-continuous corner patch there needs "
                                 "the blends' cubic terms across to be the face's, which is "
                                 "built on planes only"
                                 % (angles[k], _face_name(shape, meeting.faces[k])), meeting.name)
            leaving = contacts[k][1]
            for mine, other in ((leaving[0], leaving[1]), (leaving[1], leaving[0])):
                index, s, v, normal, _ = mine
                flats = out.setdefault(index, [])
                # a crossing of no length ends at the same section for both its corners
                flat = next((f for f in flats if abs(f.s - s) <= 1e-9 * max(1.0, abs(s))), None)
                if flat is None:
                    flat = FlatEnd(s)
                    flats.append(flat)
                flat.sides.setdefault(v, (normal, []))[1].append(other[4])
    return out
