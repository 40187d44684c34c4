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
curved face d is the height of B above the face along n (``_height_series``):
the rows then hold the face's own third and fourth order terms, and they are
still affine in the net.
"""

from dataclasses import dataclass, field
from math import factorial

import numpy as np
import FreeCAD
import scipy.sparse as sp
from scipy.interpolate import BSpline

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
    tangents at that contact (3,)], the face's Part surface (None for a plane), the
    contact's parameters on it)}, only for the skewed contacts.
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


def _row_mixes(v, directions, along, across, net):
    """[(3,) how much of d_vvv, d_svvv, d_vvvv each row at one contact holds]."""
    rows = [np.array([1.0, 0.0, 0.0])]                               # d_vvv
    B_s = along[1] @ net[:, 0 if v == 0.0 else -1]
    B_v = np.einsum("i,j,ijc->c", along[0], across[v][1], net)
    sigmas = _independent(directions, B_s, B_v)
    if len(sigmas) == 1:
        (s_s, s_v), = sigmas
        rows.append(np.array([0.0, 2.0 * s_s, s_v]))
    else:
        # two corners share the contact (an apex's crossing of no length): both
        # mixed rows together are the whole fourth-order contact
        rows += [np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])]
    return rows


# Truncated Taylor series in (s, v) to order JET, as (len(_TERMS),) coefficient arrays
JET = 4
_TERMS = [(i, j) for i in range(JET + 1) for j in range(JET + 1 - i)]
_INDEX = {ij: k for k, ij in enumerate(_TERMS)}
_PRODUCT = np.array([(a, b, _INDEX[(ia + ib, ja + jb)])
                     for a, (ia, ja) in enumerate(_TERMS) for b, (ib, jb) in enumerate(_TERMS)
                     if ia + ib + ja + jb <= JET])


def _mul(a, b):
    out = np.zeros(len(_TERMS))
    np.add.at(out, _PRODUCT[:, 2], a[_PRODUCT[:, 0]] * b[_PRODUCT[:, 1]])
    return out


def _face_series(dp, dq, coefficients):
    """(len(_TERMS), 3): F(p0 + dp, q0 + dq) from F's Taylor ``coefficients``
    {(a, b): (3,)} at (p0, q0)."""
    one = np.zeros(len(_TERMS))
    one[0] = 1.0
    p_powers, q_powers = [one], [one]
    for _ in range(JET):
        p_powers.append(_mul(p_powers[-1], dp))
        q_powers.append(_mul(q_powers[-1], dq))
    return sum(np.outer(_mul(p_powers[a], q_powers[b]), c) for (a, b), c in coefficients.items())


def _height_series(surface, uv, normal, jet):
    """(len(_TERMS),): the height n . (B - F) of the blend above the face, F the face's
    point whose tangential offset from B is zero, as a series in the blend's (s, v)
    about the contact; ``jet`` (len(_TERMS), 3) is B's series.  The height is zero on
    the face and has gradient n there: it defines the face as well as the distance
    does (the rows only ask which derivatives vanish), and unlike the distance it is
    found by a Newton iteration on series: each pass gains one order."""
    n = np.asarray(normal, dtype=float)
    tangents = np.linalg.svd(n.reshape(1, 3))[2][1:]                # (2, 3)
    p0, q0 = uv
    coefficients = {}
    for a in range(JET + 1):
        for b in range(JET + 1 - a):
            d = surface.value(p0, q0) if a == b == 0 else surface.getDN(p0, q0, a, b)
            coefficients[(a, b)] = np.array(tuple(d)) / (factorial(a) * factorial(b))
    step = np.linalg.inv(tangents @ np.column_stack((coefficients[(1, 0)], coefficients[(0, 1)])))
    dp, dq = np.zeros(len(_TERMS)), np.zeros(len(_TERMS))
    for _ in range(JET + 1):
        miss = (_face_series(dp, dq, coefficients) - jet) @ tangents.T   # (terms, 2)
        change = miss @ step.T
        dp, dq = dp - change[:, 0], dq - change[:, 1]
    return (jet - _face_series(dp, dq, coefficients)) @ n


# the series terms the rows hold: (order along s, order across v)
_HELD = ((0, 3), (1, 3), (0, 4))


def _curved_rows(side, rows, along, across, v, net):
    """[(C (count, nv, 3), constant)] with sum C_ij . P_ij + constant the rows ``rows``
    (each (3,): how much of d_vvv, d_svvv, d_vvvv) on a curved face.  The height's
    derivatives are affine in the blend's B_vvv, B_svvv, B_vvvv (their products would
    be of order six): their coefficients by unit changes, the constant from the net."""
    normal, _, surface, uv = side
    weights = {(a, b): np.outer(along[a], across[v][b]) for a, b in _TERMS}
    jet = np.array([np.einsum("ij,ijc->c", weights[ij], net) / (factorial(ij[0]) *
                                                               factorial(ij[1]))
                    for ij in _TERMS])

    def held_derivatives(series):
        return np.array([series[_INDEX[ij]] * factorial(ij[0]) * factorial(ij[1])
                         for ij in _HELD])
    base = held_derivatives(_height_series(surface, uv, normal, jet))
    linear = np.zeros((3, 3, 3))                            # quantity, term, coordinate
    for m, ij in enumerate(_HELD):
        for c in range(3):
            changed = jet.copy()
            changed[_INDEX[ij], c] += 1.0 / (factorial(ij[0]) * factorial(ij[1]))
            linear[:, m, c] = held_derivatives(_height_series(surface, uv, normal, changed)) - base
    derivatives = np.array([jet[_INDEX[ij]] * factorial(ij[0]) * factorial(ij[1])
                            for ij in _HELD])               # (term, 3) of the net as it is
    constant = base - np.einsum("kmc,mc->k", linear, derivatives)
    out = []
    for mix in rows:
        C = np.zeros(net.shape)
        for k in range(3):
            for m, ij in enumerate(_HELD):
                C += mix[k] * weights[ij][:, :, None] * linear[k, m][None, None, :]
        out.append((C, float(np.dot(mix, constant))))
    return out


def flat_rows(flats, joined, v_knots, v_degree, net, held):
    """(A, b) rows A p + b = 0 in the solver's layout (4 dofs per pole) on the free
    poles of ``net`` (count, nv, 3) that hold the FlatEnds (module docstring).
    Each row is scaled to a unit norm (the derivatives across are large numbers)."""
    count, nv = net.shape[:2]
    if joined["periodic"]:
        raise ValueError("flat ends on a closed blend")
    held = sorted(set(held))
    free = [j for j in range(nv) if j not in held]
    orders = tuple(range(JET + 1))
    across = {v: _basis_derivatives(v_knots, v_degree, v, orders) for v in (0.0, 1.0)}
    row, col, val, rhs = [], [], [], []
    for flat in flats:
        along = _basis_derivatives(joined["knots"], joined["degree"], flat.s, orders)
        for v, side in sorted(flat.sides.items()):
            n = np.asarray(side[0], dtype=float)
            mixes = _row_mixes(v, side[1], along, across, net)
            if side[2] is None:
                # a plane: the height n . (B - P) is linear in the net
                planar = [np.outer(along[a], across[v][b]) for a, b in _HELD]
                rows = [(sum(m * w for m, w in zip(mix, planar))[:, :, None] * n, 0.0)
                        for mix in mixes]
            else:
                rows = _curved_rows(side, mixes, along, across, v, net)
            for C, constant in rows:
                size = np.sqrt((C[:, free] ** 2).sum())
                if size == 0.0:
                    raise ValueError("a flat end outside the blend's free rows")
                r = len(rhs)
                for i, j, c in zip(*np.nonzero(C[:, free])):
                    row.append(r)
                    col.append(4 * (i * nv + free[j]) + c)
                    val.append(C[i, free[j], c] / size)
                rhs.append((float((C[:, held] * net[:, held]).sum()) + constant) / size)
    return (sp.coo_matrix((val, (row, col)), shape=(len(rhs), 4 * count * nv)),
            np.array(rhs, dtype=float))


def flat_section_basis(poles_across):
    """The v basis of a blend with flat ends: at least FLAT_POLES_ACROSS poles, so that
    the poles the flat rows hold (the fourth from each side) are not the ones the
    other side holds too."""
    from .dnurbs_blend import section_basis
    return section_basis(max(poles_across, FLAT_POLES_ACROSS))


def _is_plane(face):
    return type(face.Surface).__name__ == "Plane"


def _end_link_index(chain, which):
    return 0 if which == 0 else len(chain.links) - 1


def _contacts(meeting, chains, sources):
    """[(face index, [(chain index, s, v, normal, section tangent, face parameters)])]:
    the end sections leaving each of the corner ball's contacts."""
    out = []
    for k, point in enumerate(meeting.ball.points):
        leaving = []
        for e in meeting.ends:
            chain = chains[e.index]
            s = float(chain.ends[e.which].s_cut)
            ends = sources[e.index].section(s, _end_link_index(chain, e.which))
            for v, p, n, d, uv in ((0.0, ends.p1, ends.n1, ends.d1, ends.uv1),
                                   (1.0, ends.p2, ends.n2, ends.d2, ends.uv2)):
                if norm(np.asarray(p) - np.asarray(point)) < SAME_POINT:
                    leaving.append((e.index, s, v, np.asarray(n), np.asarray(d), uv))
        out.append((k, leaving))
    return out


def _angle(a, b, signed=False):
    cos = float(a.dot(b)) / (norm(a) * norm(b))
    return float(np.degrees(np.arccos(np.clip(cos if signed else abs(cos), -1.0, 1.0))))


def skewed_on_curved(corners, chains, sources):
    """Whether any of the ``corners`` (cut, ball set) meets skewed at a contact on a
    curved face."""
    for meeting in corners:
        for k, leaving in _contacts(meeting, chains, sources):
            if (len(leaving) == 2 and not _is_plane(meeting.faces[k]) and
                    abs(_angle(leaving[0][4], leaving[1][4]) - 90.0) > SQUARE_TOL):
                return True
    return False


def plan_skewed_corners(corners, chains, sources):
    """{chain index: [FlatEnd]} for the G2 ``corners`` (meetings of kind "corner",
    cut, ball set) whose end sections meet skewed.

    The corner patch collapses at one contact, c_A, where the rows ask nothing of
    the blends; a corner skewed only where it would collapse anyway is built as
    before (a quarter cylinder's rim corner).  Any other skewed corner collapses at
    its widest contact (there the reparametrizations fold least) and is marked
    (``meeting.collapse``, the face index, and ``meeting.skew``, the angles in
    degrees) for corner_faces.py.  Its blends get flat ends at its skewed contacts:
    at c_A too when another contact is skewed (an apex's corners), since blends
    with cubic terms across there bend the patch sharply round its collapsed point
    (largest curvature x r 43 instead of 20 on the hexagonal apex, measured before
    corner_patch held the patch's speed off its sides there); a corner skewed only
    at c_A (a wedge's, a parallelogram prism's) needs none.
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
            face = meeting.faces[k]
            surface = None if _is_plane(face) else face.Surface
            leaving = contacts[k][1]
            for mine, other in ((leaving[0], leaving[1]), (leaving[1], leaving[0])):
                index, s, v, normal, _, uv = mine
                if surface is not None and uv is None:
                    uv = surface.parameter(FreeCAD.Vector(*meeting.ball.points[k]))
                flats = out.setdefault(index, [])
                # a crossing of no length ends at the same section for both its corners
                flat = next((f for f in flats if abs(f.s - s) <= 1e-9 * max(1.0, abs(s))), None)
                if flat is None:
                    flat = FlatEnd(s)
                    flats.append(flat)
                flat.sides.setdefault(v, (normal, [], surface, uv))[1].append(other[4])
    return out
