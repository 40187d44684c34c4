# SPDX-License-Identifier: GPL-3.0-or-later
"""The D-NURBS patch that fills the corner where three rounded edges meet.

The three blends end at their sections through the corner ball (corner_ball.py);
the end sections bound a curvilinear triangle with corners c_A, c_B, c_C, the
ball's contacts with the faces A, B, C.  One tensor-product patch Q(u, v) fills
it, its side u = 0 collapsed to c_A (face A is chosen planar when one is):

    v = 0 : Q(u, 0) = the end section of blend AB, from c_A to c_B,
    v = 1 : Q(u, 1) = the end section of blend CA, from c_A to c_C,
    u = 1 : Q(1, v) = the end section of blend BC, from c_B to c_C.

Across each side the patch continues the blend B(s, w) to second order through a
reparametrization (s, w) = (s_e + a t + g t^2 / 2, w(x) + b t + d t^2 / 2), t the
distance into the patch (paper section 7.3 asks for position, normal and, here,
curvature agreement; reparametrization is the exact way to get them):

    G1 : Q_t = a D + b S'
    G2 : Q_tt = a^2 D_ss + 2 a b D_sw + b^2 S_ww + g D + d S'

with D = B_s, S' = B_w along the end section and cubic polynomials a, b, g, d of
the side parameter (a = b = g = d = 0 at the collapsed corner).  Their
coefficients are chosen so that the rows each side fixes agree where two sides
meet (the 3 x 3 corner blocks at c_B and c_C; Codazzi-Mainardi makes that
possible); the rows are then exact, every seam is G1 / G2 by construction.  The
rest of the net is the minimum of the thin-plate-under-tension energy
(eq. 15) with those rows held (patch_energy.py).

The products raise the degree: the patch has degree 5 + 2 x 3 = 11 (G2) or
5 + 2 = 7 (G1), with the blends' section knots raised to keep only the
continuity the data have.
"""

from dataclasses import dataclass

import numpy as np
import FreeCAD
import Part

from . import bernstein
from .patch_energy import Basis1D, apply_stiffness, patch_energy, relax_grid, relax_grids
from .vec3 import norm, vec

POLY_DEGREE = {"G1": 2, "G2": 3}        # degree of the reparametrization polynomials
ROWS = {"G1": 2, "G2": 3}               # rows each side fixes
CONTINUITY_AT_KNOTS = {"G1": 3, "G2": 2}  # the data's smoothness at the section knots
# mm: the rows two sides fix at a corner must agree this well.  The blends meet their
# faces within about 1e-8 mm / 1e-7 rad (blend_patch.Tolerances), so where a corner
# lies on a curved face their rows disagree by that much; the fixed poles take the
# mean and the seams are measured afterwards (validation.py).
BLOCK_TOL = 2e-8


class CornerFailure(ArithmeticError):
    """The corner cannot be filled as asked (the message says why)."""


@dataclass
class BlendEnd:
    """A blend surface's end bounding the corner.

    surface : Part.BSplineSurface, u along the chain, v in [0, 1] across.
    s_end : u of the end section; sigma : +1 when u grows into the corner.
    start : the point (3,) the side runs from (c_A, or c_B for BC).
    knots : interior knots of the blend's v basis.
    """
    surface: object
    s_end: float
    sigma: float
    start: np.ndarray
    knots: tuple

    def __post_init__(self):
        first = vec(self.surface.value(self.s_end, 0.0))
        last = vec(self.surface.value(self.s_end, 1.0))
        self.flip = norm(last - self.start) < norm(first - self.start)
        self.end = first if self.flip else last

    def w(self, x):
        return 1.0 - x if self.flip else x

    def data(self, xs):
        """Dict of (len(xs), 3) arrays S, D, Sp, DD, DS, SS at side parameters ``xs``."""
        dw = -1.0 if self.flip else 1.0
        s, sig, surf = self.s_end, self.sigma, self.surface
        rows = {k: [] for k in ("S", "D", "Sp", "DD", "DS", "SS")}
        for x in xs:
            w = self.w(x)
            for key, (i, j) in (("D", (1, 0)), ("Sp", (0, 1)), ("DD", (2, 0)),
                                ("DS", (1, 1)), ("SS", (0, 2))):
                rows[key].append(tuple(surf.getDN(s, w, i, j)))
            rows["S"].append(tuple(surf.value(s, w)))
        # the signs scale whole columns: the same products as row by row
        scale = {"D": sig, "Sp": dw, "DS": sig * dw}
        out = {}
        for key, values in rows.items():
            out[key] = np.array(values, dtype=float).reshape(len(xs), 3)
            if key in scale:
                out[key] = scale[key] * out[key]
        return out


def corner_basis(ends, continuity, poly_degree=None):
    """The Basis1D along sides whose data come from ``ends`` (same side parameter), for
    reparametrization polynomials of ``poly_degree`` (default POLY_DEGREE)."""
    m = poly_degree or POLY_DEGREE[continuity]
    degree = 5 + 2 * m if continuity == "G2" else 5 + m
    mult = degree - CONTINUITY_AT_KNOTS[continuity]
    inner = set()
    for e in ends:
        for k in e.knots:
            inner.add(round(1.0 - k if e.flip else k, 12))
    knots = [0.0] * (degree + 1)
    for k in sorted(inner):
        knots += [k] * mult
    knots += [1.0] * (degree + 1)
    return Basis1D(degree, tuple(knots))


class _Side:
    """One side's rows as functions of its reparametrization polynomials.

    The rows come from data sampled at the basis' Greville points and
    interpolated (``colloc``); every product lies in the basis, so the
    interpolation is exact.
    """

    def __init__(self, end, basis, continuity, at_one, across, degree):
        self.end, self.basis = end, basis
        self.rows = ROWS[continuity]
        count = basis.count
        self.x = np.array([np.mean(basis.knots[j + 1:j + basis.degree + 1]) for j in range(count)])
        self.colloc = np.linalg.inv(basis.design(self.x))
        self.data = end.data(self.x)
        self.row0 = self.colloc @ self.data["S"]
        self.E = bernstein.basis(degree, self.x)                 # (count, m + 1)
        # clamped-end coefficients of the other direction's basis: the side is at
        # v = 1 / u = 1 when ``at_one`` (its rows count down there, and the
        # distance t into the patch runs against the parameter)
        at = 1.0 if at_one else 0.0
        n1 = across.design([at], 1)[0]
        n2 = across.design([at], 2)[0]
        idx = [-1, -2, -3] if at_one else [0, 1, 2]
        sign = -1.0 if at_one else 1.0
        self.c1 = 1.0 / (sign * n1[idx[1]])
        self.n2 = (n2[idx[0]], n2[idx[1]], n2[idx[2]])
        self._jacobians = {}

    def rows_at(self, polys, sel, jacobian=False):
        """Rows 0, 1(, 2) at basis indices ``sel``: list of (len(sel), 3) arrays, and
        with ``jacobian`` their derivatives (len(sel), 3, npoly, m + 1) by the
        Bernstein coefficients of ``polys`` (a, b(, g, d))."""
        C = self.colloc[sel]                                     # (k, count)
        d, E = self.data, self.E
        vals = [E @ p for p in polys]
        A, B = vals[0][:, None], vals[1][:, None]
        row0 = self.row0[sel]
        first = A * d["D"] + B * d["Sp"]
        row1 = row0 + self.c1 * (C @ first)
        out = [row0, row1]
        jac = None
        if jacobian:
            jac = [block.copy() for block in self._fixed_jacobian(sel, len(polys))]
        if self.rows == 3:
            G, Dd = vals[2][:, None], vals[3][:, None]
            second = (A * A * d["DD"] + 2 * A * B * d["DS"] + B * B * d["SS"]
                      + G * d["D"] + Dd * d["Sp"])
            n20, n21, n22 = self.n2
            row2 = (C @ second - n20 * row0 - n21 * row1) / n22
            out.append(row2)
            if jacobian:
                # d second / da, d second / db, all three coordinates at once
                da = 2 * A * d["DD"] + 2 * B * d["DS"]
                db = 2 * A * d["DS"] + 2 * B * d["SS"]
                for c in range(3):
                    for k, f in enumerate((da[:, c], db[:, c])):
                        jac[2][:, c, k] = (C @ (f[:, None] * E)) / n22
                jac[2][:, :, :2] -= n21 / n22 * jac[1][:, :, :2]
        return out, jac

    def _fixed_jacobian(self, sel, npoly):
        """The parts of ``rows_at``'s Jacobian that do not depend on the polynomials:
        row 1's whole, row 2's by g and d (the Gauss-Newton steps ask again at the
        same ``sel``; the same arithmetic, made once)."""
        key = (tuple(int(i) for i in sel), npoly)
        found = self._jacobians.get(key)
        if found is not None:
            return found
        C, d, E = self.colloc[sel], self.data, self.E
        jac = [np.zeros((len(sel), 3, npoly, E.shape[1])) for _ in range(self.rows)]
        for c in range(3):
            jac[1][:, c, 0] = self.c1 * (C @ (d["D"][:, c, None] * E))
            jac[1][:, c, 1] = self.c1 * (C @ (d["Sp"][:, c, None] * E))
        if self.rows == 3:
            n22 = self.n2[2]
            for c in range(3):
                for k, f in ((2, d["D"][:, c]), (3, d["Sp"][:, c])):
                    jac[2][:, c, k] = (C @ (f[:, None] * E)) / n22
        self._jacobians[key] = jac
        return jac

    def rows_full(self, polys):
        return self.rows_at(polys, np.arange(self.basis.count))[0]


def _tangent_coeffs(target, u_vec, w_vec):
    """(alpha, beta) with alpha u + beta w closest to target."""
    A = np.column_stack((u_vec, w_vec))
    return np.linalg.lstsq(A, target, rcond=None)[0]


class CornerPatch:
    """Builds the corner surface for blend ends AB (v = 0), CA (v = 1), BC (u = 1).

    ab, ca start at c_A; bc starts at c_B.  plane : (point, normal) of face A when
    it is planar (the collapsed corner then holds curvature continuity too), else
    None.  ``surface`` is the Part.BSplineSurface once ``build`` has run.
    shaped : of the reparametrizations that make the rows agree, the one of least
    energy: (G1) where the sides' blends have third rows too (an apex's corners),
    (G2) at skewed corners, where the least-norm one may fold.
    poly_degree : degree of the reparametrization polynomials (default POLY_DEGREE).
    At a skewed G2 corner the least-norm cubics turned negative (folded) where
    quartics or quintics did not (a pentagonal apex, every edge of a square
    pyramid); the energy descent avoids that with cubics on every corpus corner,
    and corner_faces.py keeps the higher degrees as its fallback.
    """

    def __init__(self, ab, ca, bc, continuity, corner_normal, plane=None, tension=0.0,
                 shaped=False, poly_degree=None):
        self.continuity = continuity
        self.shaped = shaped
        m = poly_degree or POLY_DEGREE[continuity]
        self.bu = corner_basis([ab, ca], continuity, m)
        self.bv = corner_basis([bc], continuity, m)
        self.sides = [_Side(ab, self.bu, continuity, False, self.bv, m),
                      _Side(ca, self.bu, continuity, True, self.bv, m),
                      _Side(bc, self.bv, continuity, True, self.bu, m)]
        self.c_a = vec(ab.surface.value(ab.s_end, ab.w(0.0)))
        self.normal_a = corner_normal
        self.plane = plane
        self.tension = tension
        self.m = m
        self.npoly = 2 if continuity == "G1" else 4
        self.scale = max(norm(ab.end - self.c_a), norm(ca.end - self.c_a), 1e-9)
        self.anchors = None             # unknowns held at the reference (_conditions)

    # -- the reparametrization polynomials
    def _unpack(self, x):
        """[[a, b, (g, d)] per side] Bernstein coefficient arrays from the unknowns x.
        Sides AB and CA vanish at the collapsed corner (their first coefficient is 0)."""
        out, k = [], 0
        for side in range(3):
            polys = []
            for _ in range(self.npoly):
                if side < 2:
                    polys.append(np.r_[0.0, x[k:k + self.m]])
                    k += self.m
                else:
                    polys.append(np.array(x[k:k + self.m + 1]))
                    k += self.m + 1
            out.append(polys)
        return out

    def _layout(self):
        """For each side, the (npoly, m + 1) -> unknown-index map (-1: held at 0)."""
        out, k = [], 0
        for side in range(3):
            idx = -np.ones((self.npoly, self.m + 1), dtype=int)
            first = 1 if side < 2 else 0
            for j in range(self.npoly):
                n = self.m + 1 - first
                idx[j, first:] = np.arange(k, k + n)
                k += n
            out.append(idx)
        return out

    def _rows(self, x):
        polys = self._unpack(x)
        return [side.rows_full(p) for side, p in zip(self.sides, polys)]

    def _mismatch(self, x, jacobian=False):
        """Disagreement of the rows where two sides meet (the 3 x 3 or 2 x 2 blocks
        at c_B and c_C), relative to the corner size; with ``jacobian`` also its
        derivative by x."""
        polys = self._unpack(x)
        r = ROWS[self.continuity]
        mu, mv = self.bu.count - 1, self.bv.count - 1
        near_u1 = np.array([mu - k for k in range(r)])
        ab, jab = self.sides[0].rows_at(polys[0], near_u1, jacobian)
        ca, jca = self.sides[1].rows_at(polys[1], near_u1, jacobian)
        bc0, jbc0 = self.sides[2].rows_at(polys[2], np.arange(r), jacobian)
        bc1, jbc1 = self.sides[2].rows_at(polys[2], np.array([mv - l for l in range(r)]),
                                          jacobian)
        res, jac = [], []
        if jacobian:
            held_columns = [(idx[idx >= 0], idx >= 0) for idx in self._layout()]
        for k in range(r):
            for l in range(r):
                res.append(ab[l][k] - bc0[k][l])
                res.append(ca[l][k] - bc1[k][l])
                if not jacobian:
                    continue
                for pairs in (((0, jab[l][k], 1.0), (2, jbc0[k][l], -1.0)),
                              ((1, jca[l][k], 1.0), (2, jbc1[k][l], -1.0))):
                    J = np.zeros((3, x.size))
                    for side, block, sign in pairs:
                        # each side's unknowns are distinct (_layout), so adding by
                        # fancy index is np.add.at, all three coordinates at once
                        columns, held = held_columns[side]
                        J[:, columns] += sign * block[:, held]
                    jac.append(J)
        res = np.concatenate(res) / self.scale
        if not jacobian:
            return res
        return res, np.concatenate(jac) / self.scale

    def _initial(self):
        """Linear polynomials matching the tangents at c_B and c_C (first order)."""
        s_ab, s_ca, s_bc = self.sides
        def ends(side):
            d = side.end.data([0.0, 1.0])
            return d
        dab, dca, dbc = ends(s_ab), ends(s_ca), ends(s_bc)
        # at c_B: Q_v = bc's S' at 0 = a1 D1 + b1 S1' ; -Q_u = -(ab's S' at 1) = a3 D3 + b3 S3'
        a1, b1 = _tangent_coeffs(dbc["Sp"][0], dab["D"][1], dab["Sp"][1])
        a3b, b3b = _tangent_coeffs(-dab["Sp"][1], dbc["D"][0], dbc["Sp"][0])
        # at c_C: -Q_v = -(bc's S' at 1) = a2 D2 + b2 S2' ; -Q_u = -(ca's S' at 1) = a3 D3 + b3 S3'
        a2, b2 = _tangent_coeffs(-dbc["Sp"][1], dca["D"][1], dca["Sp"][1])
        a3c, b3c = _tangent_coeffs(-dca["Sp"][1], dbc["D"][1], dbc["Sp"][1])
        m = self.m
        ramp = np.arange(1, m + 1) / m
        x = []
        for va, vb in ((a1, b1), (a2, b2)):
            x += list(va * ramp) + list(vb * ramp)
            if self.npoly == 4:
                x += [0.0] * (2 * m)
        lin = np.linspace(0.0, 1.0, m + 1)
        x += list(a3b + (a3c - a3b) * lin) + list(b3b + (b3c - b3b) * lin)
        if self.npoly == 4:
            x += [0.0] * (2 * (m + 1))
        return np.array(x)

    def _conditions(self, x, jacobian=False):
        """The corner blocks' mismatch (``_mismatch``) and, with ``anchors``, those
        unknowns' differences from their reference values."""
        if self.anchors is None:
            return self._mismatch(x, jacobian)
        index, values = self.anchors
        extra = x[index] - values
        if not jacobian:
            return np.concatenate((self._mismatch(x), extra))
        r, J = self._mismatch(x, jacobian=True)
        E = np.zeros((len(index), x.size))
        E[np.arange(len(index)), index] = 1.0
        return np.concatenate((r, extra)), np.vstack((J, E))

    def _anchor_collapsed_corner(self):
        """(G2 skewed corners) Hold a'(0) of the sides AB and CA, the speed at which
        the patch leaves them at the collapsed corner, at the reference's (the linear
        ramp).  Left free, the energy descent drove it nearly to zero while b'(0)
        stayed: the patch's isolines then left the sides almost along them, and
        near c_A its curvature across a side, computed in that parametrization, was
        off by up to 5e-2 / r (roundoff over a near-degenerate Jacobian; 1.6e-3 / r
        at the checker's last sample on a skew octahedron).  Holding b'(0) too bent
        the patches more (largest curvature x r 23 instead of 18 on the hexagonal
        apex)."""
        layout = self._layout()
        index = np.array([layout[side][0, 1] for side in (0, 1)])
        self.anchors = (index, self._initial()[index])

    def _correct(self, x, ref=None, max_iter=30):
        """(x, residual): Gauss-Newton on the corner blocks' mismatch (and the anchors,
        ``_conditions``) from ``x`` by least-norm steps; with ``ref`` the first step
        goes to the least-norm change from ``ref`` instead."""
        r = self._conditions(x)
        previous = np.inf
        for it in range(max_iter):
            size = np.abs(r).max() * self.scale
            if size <= 1e-4 * BLOCK_TOL or size > 0.5 * previous:
                break                                   # converged, or no longer improving
            previous = size
            J = self._conditions(x, jacobian=True)[1]
            if it == 0 and ref is not None:
                # least ||x + dx - ref|| subject to J dx = -r
                target = ref - x
                dx = target + np.linalg.lstsq(J, -r - J @ target, rcond=1e-9)[0]
            else:
                dx = np.linalg.lstsq(J, -r, rcond=1e-9)[0]
            x = x + dx
            r = self._conditions(x)
        return x, r

    def solve_rows(self, max_iter=30, check_folds=True):
        """Choose the reparametrization polynomials; raise CornerFailure if the corner
        rows cannot be made to agree (or, with ``check_folds``, they fold).

        The rows must agree where two sides meet: a few nonlinear equations (the G2
        rows are quadratic in a, b) in more unknowns than equations.  The first
        Gauss-Newton step goes to the least-norm change from the linear reference
        polynomials; the following ones correct by least-norm steps.
        """
        ref = self._initial()
        x, r = self._correct(ref.copy(), ref, max_iter)
        worst = float(np.abs(r).max()) * self.scale
        if self.anchors is not None:
            worst = float(np.abs(self._mismatch(x)).max()) * self.scale
        if worst > BLOCK_TOL:
            raise CornerFailure("the rows of the blends cannot be matched at the corner "
                                "(%.2g mm)" % worst)
        if check_folds and self._folds(x):
            raise CornerFailure("the corner patch would fold back on itself")
        self.x = x
        self.mismatch = worst
        return self._rows(x)

    # -- the net
    def build(self):
        descend = self.shaped and self.continuity == "G2"
        if descend:
            self._anchor_collapsed_corner()
        self.solve_rows(check_folds=not descend)
        if self.shaped and self.continuity == "G1":
            self._shape_rows()
        if descend:
            self._descend_rows()
            if self._folds(self.x):
                raise CornerFailure("the corner patch would fold back on itself")
        self.poles = self._net(self.x)
        self.surface = self._part_surface()
        return self.surface

    def _net(self, x):
        """The relaxed net (nu, nv, 3) for the reparametrization unknowns ``x``."""
        poles, fixed, planes = self._held(x)
        self.fixed = fixed
        return relax_grid(self.bu, self.bv, *self._densities(), poles, fixed, planes)

    def _nets(self, xs):
        """``_net`` of each of ``xs`` (the held poles are the same ones for every x):
        one solve with a right-hand side per x."""
        held = [self._held(x) for x in xs]
        return relax_grids(self.bu, self.bv, *self._densities(), [h[0] for h in held],
                           held[0][1], held[0][2])

    def _held(self, x):
        """(poles (nu, nv, 3) with the held ones set, held mask (nu, nv), flat-ring plane
        constraints) for the reparametrization unknowns ``x``."""
        ab, ca, bc = self._rows(x)
        nu, nv = self.bu.count, self.bv.count
        r = len(ab)
        poles = np.zeros((nu, nv, 3))
        count = np.zeros((nu, nv))
        fixed = np.zeros((nu, nv), dtype=bool)

        # whole rows at once, in the order pole by pole took them: every pole sums
        # its contributions (where sides' rows share it) in the same order
        for l in range(r):
            for j, rows in ((l, ab[l]), (nv - 1 - l, ca[l])):
                poles[:, j] += rows
                count[:, j] += 1
                fixed[:, j] = True
            poles[nu - 1 - l, :] += bc[l]
            count[nu - 1 - l, :] += 1
            fixed[nu - 1 - l, :] = True
        for j in range(nv):
            poles[0, j] = self.c_a * max(count[0, j], 1)
            count[0, j] = max(count[0, j], 1)
            fixed[0, j] = True
        poles[fixed] /= count[fixed][:, None]
        # the free poles need no start: the equilibrium is one linear solve of the
        # held ones (patch_energy.relax_grid)
        planes = []
        for i in self._flat_rings():
            for j in range(nv):
                if not fixed[i, j]:
                    planes.append((i * nv + j, self.normal_a, float(self.normal_a.dot(self.c_a))))
        return poles, fixed, planes

    def _flat_rings(self):
        """Rings round the collapsed corner held in face A's plane: the first for G1
        (tangent plane), the second too for G2 (flat point)."""
        if self.plane is None:
            return ()
        return (1, 2) if self.continuity == "G2" else (1,)

    def _densities(self):
        """(tension, rigidity) of eq. (15) made isotropic for the corner's size; rounded
        to 10 digits so that equal corners (a box's eight) share one factorization
        (patch_energy's cache)."""
        wu = float("%.10g" % self.scale)
        wv = float("%.10g" % max(norm(self.sides[2].end.end - self.sides[2].end.start), 1e-9))
        return ((self.tension / wu ** 2, self.tension / wv ** 2),
                (1.0 / wu ** 4, 2.0 / (wu * wv) ** 2, 1.0 / wv ** 4))

    def _shape_rows(self):
        """Of the G1 reparametrizations that make the corner blocks agree (those rows
        are linear in x, so they form x + N y), take the one whose relaxed patch has
        the least energy (eq. 15): the relaxed net is affine in x, so the energy is a
        quadratic in y.  Kept unless it would fold the patch."""
        J = self._mismatch(self.x, jacobian=True)[1]
        _, sv, vt = np.linalg.svd(J)
        rank = int((sv > 1e-9 * sv[0]).sum())
        N = vt[rank:].T
        if N.shape[1] == 0:
            return
        base = self._net(self.x)
        columns = [self._net(self.x + N[:, k]) - base for k in range(N.shape[1])]
        tension, rigidity = self._densities()
        H = np.array([[patch_energy(self.bu, self.bv, tension, rigidity, a, b)
                       for b in columns] for a in columns])
        g = np.array([patch_energy(self.bu, self.bv, tension, rigidity, a, base)
                      for a in columns])
        y = np.linalg.lstsq(H, -g, rcond=1e-12)[0]
        x = self.x + N @ y
        worst = float(np.abs(self._mismatch(x)).max()) * self.scale
        if worst > BLOCK_TOL or self._folds(x):
            return
        self.x, self.mismatch = x, worst

    def _descend_rows(self, steps=8):
        """(G2) Of the reparametrizations that make the corner blocks agree, go towards
        the one whose relaxed patch has least energy (eq. 15).  The G2 rows are
        quadratic in x, so the solutions are a curved family: each step minimises the
        energy over the tangent directions x + N y (the relaxed net linearised in y, a
        Gauss-Newton step), returns to the family by Gauss-Newton on the mismatch and
        is kept when the energy went down.  Where the least-norm solution folds
        (a skewed corner's, solve_rows) this unfolds it."""
        tension, rigidity = self._densities()

        def stiff(net):
            return apply_stiffness(self.bu, self.bv, tension, rigidity, net)
        x = self.x
        base = self._net(x)
        pull = stiff(base)
        level = float(np.sum(base * pull))
        for _ in range(steps):
            J = self._conditions(x, jacobian=True)[1]
            _, sv, vt = np.linalg.svd(J)
            N = vt[int((sv > 1e-9 * sv[0]).sum()):].T
            if N.shape[1] == 0:
                break
            h = 1e-6 * max(1.0, float(np.abs(x).max()))
            columns = [(net - base) / h for net in self._nets([x + h * n for n in N.T])]
            pulls = [stiff(c) for c in columns]
            H = np.array([[float(np.sum(a * kb)) for kb in pulls] for a in columns])
            g = np.array([float(np.sum(a * pull)) for a in columns])
            step = N @ np.linalg.lstsq(H, -g, rcond=1e-12)[0]
            for t in (1.0, 0.5, 0.25, 0.125):
                trial, r = self._correct(x + t * step)
                if np.abs(r).max() * self.scale > BLOCK_TOL:
                    continue
                worst = float(np.abs(self._mismatch(trial)).max()) * self.scale
                if worst > BLOCK_TOL:
                    continue
                net = self._net(trial)
                kn = stiff(net)
                energy = float(np.sum(net * kn))
                if energy < level * (1.0 - 1e-9):
                    x, base, pull, level, self.mismatch = trial, net, kn, energy, worst
                    break
            else:
                break
        self.x = x

    def _folds(self, x):
        return any(bernstein.evaluate(p[0], np.linspace(0.02, 1.0, 50)).min() <= 0
                   for p in self._unpack(x))

    def _part_surface(self):
        uk, um = self.bu.occ()
        vk, vm = self.bv.occ()
        surf = Part.BSplineSurface()
        # Python floats: a FreeCAD.Vector from a numpy row costs five times more
        rows = [[FreeCAD.Vector(*p) for p in row] for row in self.poles.tolist()]
        surf.buildFromPolesMultsKnots(rows, um, vm, uk, vk, False, False,
                                      self.bu.degree, self.bv.degree)
        return surf
