# SPDX-License-Identifier: GPL-3.0-or-later
"""Setback corners: a six-sided corner region filled by two four-sided patches.

With a setback d > 0 the three blends at a trihedral vertex stop d further back
from it than at the corner ball (vertex_plan.cut_ends).  Their end sections
S_AB, S_BC, S_CA and three face curves F_A, F_B, F_C bound the corner region;
F_X lies on face X and joins the ends of the two contact curves there.  Going
round: a1 -S_AB- b1 -F_B- b2 -S_BC- c1 -F_C- c2 -S_CA- a2 -F_A- a1.

One internal curve from a2 to b2 splits the hexagon into two tensor patches
(no interior extraordinary point):

    Q1(u, v): v = 0 S_AB (a1 -> b1), u = 0 F_A, u = 1 F_B, v = 1 the internal curve,
    Q2(u, v): v = 0 S_BC (b2 -> c1), v = 1 S_CA (a2 -> c2), u = 1 F_C, u = 0 the
              internal curve (b2 -> a2).

Across each section side the patch continues the blend through a reparametrization
(corner_patch._Side: Q_t = a D + b S', Q_tt = a^2 D_ss + 2ab D_sw + b^2 S_ww + g D
+ d S').  Here a, b, g, d are linear and chosen outright, not solved for: at a
face corner (a1, b1, c1, c2) b = d = g = 0, so the patch's cross direction there
runs along the contact curve and the face curve continues it with zero curvature
(a straight contact line on a plane); a is the face curve's tangent length.  At
the ends of the internal curve (a2 on S_CA, b2 on S_BC) a D + b S' is the internal
curve's tangent, aimed at the other end.  Every corner thus has one side that
fixes its rows and one that adapts, and nothing nonlinear is left.

Q1 continues Q2 across the internal curve to second order by the same
reparametrization rows, with Q2 in the blend's place: they are linear in Q2's
poles, so Q1's three rows there are a linear map of Q2's net.  Q1's degree along
the internal curve is Q2's plus two, which keeps the products exact.  On a planar
face G1 / G2 means the first two / three rows of poles in the plane.  The free
poles of both nets go to the minimum of the thin-plate-under-tension energy
(eq. 15) under those linear conditions, in one solve.
"""

from dataclasses import dataclass

import numpy as np
import FreeCAD
import Part

from . import bernstein
from .corner_patch import _Side
from .patch_energy import Basis1D, stiffness
from .vec3 import norm

ROWS = {"G1": 2, "G2": 3}
DEGREE_Q2 = 7              # Q2 across (Bezier-like, one inner knot), Q1 along S_AB
DEGREE_SECTION = 7         # along the section sides: the blend's quintic times linear a, b
TANGENT = 1.5              # face and internal curves' end tangents, relative to their chords
FIXED_TOL = 1e-9           # mm: a condition on fixed poles only must hold that well
# degrees between the face curve and the internal curve where it leaves a section.
# The internal curve runs roughly parallel to S_AB, which leaves the face along the
# other contact curve, so Q1's corners there are narrow; half the wedge (45) makes
# the internal curve bulge and dent Q2 in at small and large setbacks.  With these
# and end tangents of 1.5 chords a box corner (r = 3) rounds with setbacks 0.05-12 mm
# (G2), 0.02-12 (G1), a prism's skewed corners (r = 1) up to 2 (G2) / 1.5 (G1); with
# 45 and 1 chord only 0.2-8 on the box.  G1 leaves the curvature across the face
# curves free, and Q1 curls there the more the narrower its corner: at 20 degrees up
# to 9 / r, at 35 under 5 / r.
INTERNAL_ANGLE = {"G2": 20.0, "G1": 35.0}


class SetbackFailure(ArithmeticError):
    """The setback corner cannot be built (the message says why)."""


@dataclass
class SetbackFace:
    """One of the two patches of a setback corner (validated like a corner face)."""
    meeting: object
    patch: object
    face: object


def _basis(degree, inner, smooth=2):
    """Clamped Basis1D on [0, 1] with the ``inner`` knots kept C^smooth."""
    knots = [0.0] * (degree + 1)
    for k in sorted({round(float(k), 12) for k in inner}):
        knots += [k] * (degree - smooth)
    return Basis1D(degree, tuple(knots + [1.0] * (degree + 1)))


def _side_knots(end):
    return [1.0 - k if end.flip else k for k in end.knots]


def _linear(v0, v1):
    return np.array([float(v0), float(v1)])


class _NetEnd:
    """Q2's boundary u = 0 (the internal curve) as the data of a side whose values are
    linear maps of Q2's scalar poles: ``data`` returns (len(xs), nu nv) arrays, so
    _Side's rows come out as the matrices taking Q2's net to Q1's rows.

    x runs along Q1's u (a2 -> b2), which is Q2's v = 1 - x; D = -Q2_u continues
    Q2 past its boundary into Q1."""

    def __init__(self, bu, bv):
        self.bu, self.bv = bu, bv
        self.n = [bu.design([0.0], k)[0] for k in range(3)]

    def data(self, xs):
        w = 1.0 - np.asarray(xs, dtype=float)
        m = [self.bv.design(w, k) for k in range(3)]
        n0, n1, n2 = self.n

        def kron(a, rows):
            return np.einsum("i,kj->kij", a, rows).reshape(len(w), -1)
        return {"S": kron(n0, m[0]), "D": -kron(n1, m[0]), "Sp": -kron(n0, m[1]),
                "DD": kron(n2, m[0]), "DS": kron(n1, m[1]), "SS": kron(n0, m[2])}


def _evaluate(basis_u, basis_v, net, u, v, du=0, dv=0):
    nu = basis_u.design([u], du)[0]
    nv = basis_v.design([v], dv)[0]
    return np.einsum("i,j,ijc->c", nu, nv, net)


def _solve_pair(target, d, s, scale=None):
    """(a, b) with a d + b s = target, and the residual relative to ``scale`` (default
    |target|)."""
    m = np.column_stack((d, s))
    ab, *_ = np.linalg.lstsq(m, target, rcond=None)
    return ab, norm(m @ ab - target) / max(scale or norm(target), 1e-12)


def _face_curve(basis, p0, d0, p1, d1):
    """Poles in ``basis`` of the quintic from p0 to p1 with derivatives d0, d1 and no
    second derivative at its ends (it continues straight contact lines to second
    order): the face curve, drawn once from its ends."""
    bezier = np.array([p0, p0 + d0 / 5, p0 + 2 * d0 / 5, p1 - 2 * d1 / 5, p1 - d1 / 5, p1])
    x = np.array([np.mean(basis.knots[j + 1:j + basis.degree + 1]) for j in range(basis.count)])
    values = bernstein.basis(5, x) @ bezier
    return np.linalg.solve(basis.design(x), values)


class SetbackCorner:
    """Builds Q1 and Q2 from the three blend ends (BlendEnd) and the face planes.

    ab starts at a1 (face A), bc at b2 (face B), ca at a2 (face A).  planes :
    {"A": (point, unit normal), "B": ..., "C": ...}.
    """

    def __init__(self, ab, bc, ca, planes, continuity, tension=0.0):
        self.ab, self.bc, self.ca = ab, bc, ca
        self.planes = planes
        self.continuity = continuity
        self.rows = ROWS[continuity]
        self.tension = tension
        self.a1, self.b1 = ab.start, ab.end
        self.b2, self.c1 = bc.start, bc.end
        self.a2, self.c2 = ca.start, ca.end
        self.bv2 = _basis(DEGREE_Q2, [0.5], smooth=DEGREE_Q2 - 1)
        self.bu2 = _basis(DEGREE_SECTION, _side_knots(bc) + _side_knots(ca))
        self.bv1 = _basis(DEGREE_Q2, [0.5], smooth=DEGREE_Q2 - 1)
        mirrored = [1.0 - k for k in self.bv2.knots[DEGREE_Q2 + 1:-(DEGREE_Q2 + 1)]]
        self.bu1 = _basis(DEGREE_Q2 + 2, mirrored + _side_knots(ab))

    # -- the reparametrization polynomials of the section sides
    def _polys(self, a0, a1, b0=0.0, g0=0.0, d0=0.0):
        """[a, b(, g, d)]: a from a0 to a1, b, g, d from the given values to 0."""
        out = [_linear(a0, a1), _linear(b0, 0.0)]
        if self.rows == 3:
            out += [_linear(g0, 0.0), _linear(d0, 0.0)]
        return out

    def _internal_start(self, end, other):
        """(a, b) so that a D + b S' at the start of ``end`` (the section's point on the
        face) leaves INTERNAL_ANGLE off the face curve (along D) towards the section
        (along S'), its length the chord to ``other``."""
        data = end.data([0.0])
        d, s = data["D"][0], data["Sp"][0]
        angle = np.radians(INTERNAL_ANGLE[self.continuity])
        target = np.cos(angle) * d / norm(d) + np.sin(angle) * s / norm(s)
        target = target / norm(target) * norm(other - end.start) * TANGENT
        (a, b), _ = _solve_pair(target, d, s)
        return a, b

    def build(self):
        r = self.rows
        ab, bc, ca = self.ab, self.bc, self.ca
        len_a = norm(self.a1 - self.a2) * TANGENT
        len_b = norm(self.b1 - self.b2) * TANGENT
        len_c = norm(self.c1 - self.c2) * TANGENT
        d_ab = ab.data([0.0, 1.0])["D"]
        d_bc = bc.data([0.0, 1.0])["D"]
        d_ca = ca.data([0.0, 1.0])["D"]
        # Q2: both section sides fixed
        a_bc, b_bc = self._internal_start(bc, self.a2)
        a_ca, b_ca = self._internal_start(ca, self.b2)
        bu2, bv2, bu1, bv1 = self.bu2, self.bv2, self.bu1, self.bv1
        nu2, nv2, nu1, nv1 = bu2.count, bv2.count, bu1.count, bv1.count
        side_bc = _Side(bc, bu2, self.continuity, False, bv2, 1)
        side_ca = _Side(ca, bu2, self.continuity, True, bv2, 1)
        rows_bc = side_bc.rows_full(self._polys(a_bc, len_c / norm(d_bc[1]), b_bc))
        rows_ca = side_ca.rows_full(self._polys(a_ca, len_c / norm(d_ca[1]), b_ca))
        net2 = np.zeros((nu2, nv2, 3))
        fixed2 = np.zeros((nu2, nv2), dtype=bool)
        for l in range(r):
            net2[:, l], net2[:, nv2 - 1 - l] = rows_bc[l], rows_ca[l]
            fixed2[:, l] = fixed2[:, nv2 - 1 - l] = True
        # Q1's side S_AB: b = 0 throughout, the cross direction along the edge
        side_ab = _Side(ab, bu1, self.continuity, False, bv1, 1)
        rows_ab = side_ab.rows_full(self._polys(len_a / norm(d_ab[0]), len_b / norm(d_ab[1])))
        # Q1 across the internal curve: rows as a linear map of Q2's net; its
        # polynomials from the corners, where Q2's rows are fixed
        net_end = _NetEnd(bu2, bv2)
        polys = self._internal_polys(net2, net_end, len_a, len_b, d_ca[0], d_bc[0])
        side_int = _Side(net_end, bu1, self.continuity, True, bv1, 1)
        maps = side_int.rows_full(polys)                        # r x (nu1, nu2 nv2)
        self.polys = polys
        unit = lambda v: v / norm(v)
        curves = (_face_curve(bv1, self.a1, len_a * unit(d_ab[0]), self.a2, -len_a * unit(d_ca[0])),
                  _face_curve(bv1, self.b1, len_b * unit(d_ab[1]), self.b2, -len_b * unit(d_bc[0])),
                  _face_curve(bv2, self.c1, len_c * unit(d_bc[1]), self.c2, -len_c * unit(d_ca[1])))
        self.poles1, self.poles2 = self._relax(net2, fixed2, rows_ab, maps, curves)
        self.surfaces = [self._part_surface(bu1, bv1, self.poles1),
                         self._part_surface(bu2, bv2, self.poles2)]
        return self.surfaces

    def _internal_polys(self, net2, net_end, len_a, len_b, dir_a, dir_b):
        """a, b(, g, d) along the internal curve: at a2 and b2 Q1's cross derivative is
        the face curve's tangent (along the contact curve there, of the chord's length)
        and its second derivative zero."""
        bu2, bv2 = self.bu2, self.bv2
        values = []
        for x, length, direction in ((0.0, len_a, dir_a), (1.0, len_b, dir_b)):
            v = 1.0 - x
            D = -_evaluate(bu2, bv2, net2, 0.0, v, 1, 0)
            S = -_evaluate(bu2, bv2, net2, 0.0, v, 0, 1)
            (a, b), res = _solve_pair(direction / norm(direction) * length, D, S)
            if res > 1e-9 or not a > 0:
                raise SetbackFailure("the patches cannot meet the face curve at the internal "
                                     "curve's end (%.2g)" % res)
            out = [a, b]
            if self.rows == 3:
                DD = _evaluate(bu2, bv2, net2, 0.0, v, 2, 0)
                DS = _evaluate(bu2, bv2, net2, 0.0, v, 1, 1)
                SS = _evaluate(bu2, bv2, net2, 0.0, v, 0, 2)
                second = a * a * DD + 2 * a * b * DS + b * b * SS
                (g, d), res = _solve_pair(-second, D, S, norm(D) * norm(S))
                if res > 1e-9:
                    raise SetbackFailure("the patches cannot meet the face curve to second "
                                         "order at the internal curve's end (%.2g)" % res)
                out += [g, d]
            values.append(out)
        return [_linear(p, q) for p, q in zip(*values)]

    def _relax(self, net2, fixed2, rows_ab, maps, curves):
        """Both nets at the minimum of eq. (15) under every linear condition.

        Unknowns: Q2's free poles and Q1's middle rows, three coordinates each.  Q1's
        first rows are S_AB's, its last rows ``maps`` applied to Q2's net; the poles
        of the face curves F_A, F_B, F_C (``curves``, poles along the side) are held."""
        r = self.rows
        nu1, nv1 = self.bu1.count, self.bv1.count
        nu2, nv2 = self.bu2.count, self.bv2.count
        n2 = nu2 * nv2
        free2 = np.flatnonzero(~fixed2.ravel())
        mid = np.arange(r, nv1 - r)
        m2, m1 = free2.size, nu1 * mid.size
        m = m2 + m1
        # per coordinate: Q2 flat = F2 y + f2, Q1 flat = F1 y + f1 (same F for x, y, z)
        F2 = np.zeros((n2, m))
        F2[free2, np.arange(m2)] = 1.0
        f2 = net2.reshape(n2, 3).copy()
        f2[free2] = 0.0
        F1 = np.zeros((nu1, nv1, m))
        f1 = np.zeros((nu1, nv1, 3))
        for l in range(r):
            f1[:, l] = rows_ab[l]
            F1[:, nv1 - 1 - l] = maps[l] @ F2
            f1[:, nv1 - 1 - l] = maps[l] @ f2
        for k, j in enumerate(mid):
            F1[:, j, m2 + k * nu1 + np.arange(nu1)] = np.eye(nu1)
        F1 = F1.reshape(nu1 * nv1, m)
        f1 = f1.reshape(nu1 * nv1, 3)
        t1, g1 = self._densities(self.a1, self.b1, self.a1, self.a2)
        t2, g2 = self._densities(self.b2, self.c1, self.b2, self.a2)
        K1 = stiffness(self.bu1, self.bv1, t1, g1)
        K2 = stiffness(self.bu2, self.bv2, t2, g2)
        H = F1.T @ K1 @ F1 + F2.T @ K2 @ F2
        G = F1.T @ K1 @ f1 + F2.T @ K2 @ f2                  # (m, 3)
        # planar faces: the first r rows of poles off each face side in its plane
        cons, rhs = [], []
        def plane_rows(F, f, index, key, plane=None):
            point, normal = plane or self.planes[key]
            row = np.concatenate([normal[c] * F[index] for c in range(3)])
            value = float(normal.dot(point)) - float(normal.dot(f[index]))
            if np.abs(row).max() < 1e-14:
                if abs(value) > FIXED_TOL and plane is None:
                    raise SetbackFailure("a fixed pole is off face %s by %.2g mm" % (key, value))
                return
            cons.append(row)
            rhs.append(value)
        # the face curves are held as they were drawn: shaped with the patches they
        # wave (the energy of a long patch pulls a short side about)
        for F, f, count, start, step, poles in ((F1, f1, nv1, 0, 1, curves[0]),
                                                (F1, f1, nv1, (nu1 - 1) * nv1, 1, curves[1]),
                                                (F2, f2, nv2, (nu2 - 1) * nv2, 1, curves[2])):
            for j in range(count):
                for axis in np.eye(3):
                    plane_rows(F, f, start + j * step, None, (poles[j], axis))
        for l in range(r):
            for j in range(nv1):
                plane_rows(F1, f1, l * nv1 + j, "A")
                plane_rows(F1, f1, (nu1 - 1 - l) * nv1 + j, "B")
            for j in range(nv2):
                plane_rows(F2, f2, (nu2 - 1 - l) * nv2 + j, "C")
        big = np.kron(np.eye(3), H)
        grad = -np.concatenate([G[:, c] for c in range(3)])
        A = np.array(cons) if cons else np.zeros((0, 3 * m))
        rhs = np.array(rhs)
        if cons:
            # several poles' planarity can follow from the same rows of Q2: keep
            # independent combinations only (the KKT system is then regular)
            U, sv, Vt = np.linalg.svd(A, full_matrices=False)
            keep = sv > 1e-10 * sv[0]
            dropped = U[:, ~keep].T @ rhs
            if dropped.size and np.abs(dropped).max() > FIXED_TOL:
                raise SetbackFailure("the patches cannot be held to the faces (%.2g mm)"
                                     % np.abs(dropped).max())
            A, rhs = sv[keep, None] * Vt[keep], U[:, keep].T @ rhs
        kkt = np.block([[big, A.T], [A, np.zeros((A.shape[0], A.shape[0]))]])
        sol = np.linalg.solve(kkt, np.r_[grad, rhs])
        y = sol[:3 * m].reshape(3, m).T
        self.constraint_residual = float(np.abs(A @ sol[:3 * m] - rhs).max()) if rhs.size else 0.0
        if self.constraint_residual > FIXED_TOL:
            raise SetbackFailure("the patches cannot be held to the faces (%.2g mm)"
                                 % self.constraint_residual)
        poles1 = (F1 @ y + f1).reshape(nu1, nv1, 3)
        poles2 = (F2 @ y + f2).reshape(nu2, nv2, 3)
        return poles1, poles2

    def _densities(self, p0, p1, q0, q1):
        wu = float("%.10g" % max(norm(p1 - p0), 1e-9))
        wv = float("%.10g" % max(norm(q1 - q0), 1e-9))
        return ((self.tension / wu ** 2, self.tension / wv ** 2),
                (1.0 / wu ** 4, 2.0 / (wu * wv) ** 2, 1.0 / wv ** 4))

    @staticmethod
    def _part_surface(bu, bv, poles):
        uk, um = bu.occ()
        vk, vm = bv.occ()
        surf = Part.BSplineSurface()
        # Python floats: a FreeCAD.Vector from a numpy row costs five times more
        rows = [[FreeCAD.Vector(*p) for p in row] for row in np.asarray(poles).tolist()]
        surf.buildFromPolesMultsKnots(rows, um, vm, uk, vk, False, False, bu.degree, bv.degree)
        return surf
