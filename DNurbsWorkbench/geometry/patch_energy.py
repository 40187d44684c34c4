# SPDX-License-Identifier: GPL-3.0-or-later
"""Static D-NURBS equilibrium of a non-rational tensor-product patch of any degree.

The corner patches need degrees the compiled solver does not take (it stops at
5; see docs/requests-round.md), so their relaxation is done here with the same
physics: the thin-plate-under-tension energy of the paper's eq. (15),

    E(p) = 1/2 p^T K p,
    K = a11 (K1_u x M_v) + a22 (M_u x K1_v)
        + b11 (K2_u x M_v) + b12 (K1_u x K1_v) + b22 (M_u x K2_v),

with M, K1, K2 the 1-D Gram matrices of the basis and its first and second
derivatives (weights frozen at 1, so the matrices separate by direction:
shared/notes/performance.md), minimised over the free control points subject to
linear constraints (the reduction p = G q + q0 of eq. 21).  Tests compare K with
``solver.matrices`` on degree-5 patches.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg as sla
from scipy.interpolate import BSpline


@dataclass(frozen=True)
class Basis1D:
    """A clamped B-spline basis: ``knots`` (count + degree + 1,) as scipy uses them."""
    degree: int
    knots: tuple

    @property
    def count(self):
        return len(self.knots) - self.degree - 1

    def design(self, x, nu=0):
        """(len(x), count) values of the basis functions (or their nu-th derivatives)."""
        return _design(self, tuple(np.atleast_1d(np.asarray(x, dtype=float))), nu)

    def occ(self):
        """(distinct knots, multiplicities) in OpenCASCADE's form."""
        values, mults = [], []
        for k in self.knots:
            if values and abs(k - values[-1]) < 1e-14:
                mults[-1] += 1
            else:
                values.append(float(k))
                mults.append(1)
        return values, mults


@lru_cache(maxsize=256)
def _design(basis, xs, nu):
    x = np.array(xs)
    count, p, t = basis.count, basis.degree, np.array(basis.knots)
    out = np.empty((x.size, count))
    for j in range(count):
        coeff = np.zeros(count)
        coeff[j] = 1.0
        spline = BSpline(t, coeff, p, extrapolate=False)
        if nu:
            spline = spline.derivative(nu)
        values = spline(x)
        # the right end of the domain belongs to the last span
        values[np.isnan(values)] = 0.0
        out[:, j] = values
    if nu == 0:
        out[x >= t[-1] - 1e-15, -1] = 1.0
    return out


@lru_cache(maxsize=64)
def gram_matrices(basis):
    """(M, K1, K2) of ``basis``: integrals of N_i N_j, N_i' N_j', N_i'' N_j''."""
    nodes, weights = np.polynomial.legendre.leggauss(basis.degree + 1)
    spans = sorted(set(basis.knots))
    xs, ws = [], []
    for a, b in zip(spans[:-1], spans[1:]):
        xs.append(0.5 * (a + b) + 0.5 * (b - a) * nodes)
        ws.append(0.5 * (b - a) * weights)
    x, w = np.concatenate(xs), np.concatenate(ws)
    out = []
    for nu in range(3):
        n = _design(basis, tuple(x), nu)
        out.append((n * w[:, None]).T @ n)
    return tuple(out)


def stiffness(basis_u, basis_v, tension, rigidity):
    """K (N, N) for poles ordered row-major (u index outer); tension (a11, a22),
    rigidity (b11, b12, b22) as in ``solver.Material``."""
    Mu, K1u, K2u = gram_matrices(basis_u)
    Mv, K1v, K2v = gram_matrices(basis_v)
    a11, a22 = tension
    b11, b12, b22 = rigidity
    K = (b11 * np.kron(K2u, Mv) + b12 * np.kron(K1u, K1v) + b22 * np.kron(Mu, K2v))
    if a11 or a22:
        K = K + a11 * np.kron(K1u, Mv) + a22 * np.kron(Mu, K1v)
    return K


def relax(K, poles, fixed, planes=()):
    """Poles (N, 3) minimising sum over x, y, z of 1/2 P^T K P.

    poles : (N, 3) start values; those of ``fixed`` (boolean (N,)) are kept.
    planes : (index, normal (3,), offset) constraints normal . P_index = offset on
        free poles, all with one normal (a flat collapsed corner).
    The energy does not change under a rotation of space, so in a frame whose third
    axis is the planes' normal the constraints hold single coordinates and the
    three coordinates decouple: three Cholesky solves with the stiffness of the
    free poles (eq. 21: the reduction p = G q + q0 just selects the free ones).
    """
    poles = np.asarray(poles, dtype=float)
    fixed = np.asarray(fixed, dtype=bool)
    if planes:
        normal = np.asarray(planes[0][1], dtype=float)
        normal = normal / np.linalg.norm(normal)
        for _, n, _ in planes:
            if np.linalg.norm(np.cross(normal, n)) > 1e-12 * np.linalg.norm(n):
                raise ValueError("relax: the plane constraints must share one normal")
        frame = np.linalg.svd(normal.reshape(1, 3))[2][[1, 2, 0]]   # rows: e1, e2, normal
    else:
        frame = np.eye(3)
    local = poles @ frame.T
    held = [fixed.copy(), fixed.copy(), fixed.copy()]
    for index, n, offset in planes:
        local[index, 2] = offset / float(np.dot(n, frame[2]))
        held[2][index] = True
    out = local.copy()
    factors = {}
    for c in range(3):
        free = np.flatnonzero(~held[c])
        if free.size == 0:
            continue
        key = held[c].tobytes()
        if key not in factors:
            factors[key] = sla.cho_factor(K[np.ix_(free, free)])
        rhs = -(K[np.ix_(free, np.flatnonzero(held[c]))] @ local[held[c], c])
        out[free, c] = sla.cho_solve(factors[key], rhs)
    return out @ frame


def _terms(basis_u, basis_v, tension, rigidity):
    """[(coefficient, A_u, B_v)] with K = sum c (A_u x B_v)."""
    Mu, K1u, K2u = gram_matrices(basis_u)
    Mv, K1v, K2v = gram_matrices(basis_v)
    a11, a22 = tension
    b11, b12, b22 = rigidity
    out = [(b11, K2u, Mv), (b12, K1u, K1v), (b22, Mu, K2v)]
    if a11 or a22:
        out += [(a11, K1u, Mv), (a22, Mu, K1v)]
    return out


def _rectangle(free):
    """(rows, cols) when the boolean grid ``free`` is a full product of index sets."""
    rows = np.flatnonzero(free.any(axis=1))
    cols = np.flatnonzero(free.any(axis=0))
    if free.sum() != rows.size * cols.size or not free[np.ix_(rows, cols)].all():
        return None
    return rows, cols


@lru_cache(maxsize=16)
def _free_block_factor(basis_u, basis_v, tension, rigidity, rows, cols):
    """Cholesky factor of the free block sum c (A[I, I] x B[J, J]).

    Cached: x and y share it within a patch, and equal corners (the eight of a box)
    share it between patches; it is most of a corner patch's cost.
    """
    rows, cols = np.array(rows), np.array(cols)
    # the Kronecker products written straight into the (i, j, i', j') layout of the
    # sum, one scratch array for all terms: the same numbers as summing np.kron's,
    # without its copies (a 48 x 48 skewed corner's block has 2300^2 entries)
    ni, nj = rows.size, cols.size
    Kff = np.zeros((ni, nj, ni, nj))
    term = np.empty_like(Kff)
    for k, A, B in _terms(basis_u, basis_v, tension, rigidity):
        np.multiply(A[np.ix_(rows, rows)][:, None, :, None], B[np.ix_(cols, cols)][None, :, None, :],
                    out=term)
        term *= k
        Kff += term
    return sla.cho_factor(Kff.reshape(ni * nj, ni * nj), overwrite_a=True, check_finite=False)


def relax_grid(basis_u, basis_v, tension, rigidity, poles, fixed, planes=()):
    """``relax`` for a tensor-product patch, using the Kronecker structure of K.

    poles : (nu, nv, 3); fixed : (nu, nv) boolean; planes as for ``relax`` with
    flat indices i * nv + j.  When each coordinate's free poles form a grid block
    (rows I x columns J) the stiffness of the free poles is sum c (A[I, I] x B[J, J])
    and the fixed poles' pull is sum c A X B^T: the full K (nu nv)^2 is never formed.
    Otherwise the dense ``relax`` does it.
    """
    return relax_grids(basis_u, basis_v, tension, rigidity, [poles], fixed, planes)[0]


def relax_grids(basis_u, basis_v, tension, rigidity, nets, fixed, planes=()):
    """``relax_grid`` for several nets with the same held poles and planes: one
    solve with a right-hand side per net."""
    nets = [np.asarray(poles, dtype=float) for poles in nets]
    shape = nets[0].shape
    nu, nv = fixed.shape
    terms = _terms(basis_u, basis_v, tension, rigidity)
    if planes:
        normal = np.asarray(planes[0][1], dtype=float)
        normal = normal / np.linalg.norm(normal)
        frame = np.linalg.svd(normal.reshape(1, 3))[2][[1, 2, 0]]
    else:
        frame = np.eye(3)
    locals_ = [poles.reshape(-1, 3) @ frame.T for poles in nets]
    held = [fixed.ravel().copy() for _ in range(3)]
    for index, n, offset in planes:
        if np.linalg.norm(np.cross(normal, n)) > 1e-12 * np.linalg.norm(n):
            raise ValueError("relax: the plane constraints must share one normal")
        for local in locals_:
            local[index, 2] = offset / float(np.dot(n, frame[2]))
        held[2][index] = True
    blocks = [_rectangle(~h.reshape(nu, nv)) for h in held]
    if any(b is None for b in blocks):
        K = sum(c * np.kron(A, B) for c, A, B in terms)
        return [relax(K, poles.reshape(-1, 3), fixed.ravel(), planes).reshape(shape)
                for poles in nets]
    outs = [local.copy() for local in locals_]
    for c in range(3):
        rows, cols = blocks[c]
        pulls = []
        for local in locals_:
            X = local[:, c].reshape(nu, nv).copy()
            X[np.ix_(rows, cols)] = 0.0
            pulls.append(sum(k * (A @ X @ B.T) for k, A, B in terms)[np.ix_(rows, cols)].ravel())
        factor = _free_block_factor(basis_u, basis_v, tuple(tension), tuple(rigidity),
                                    tuple(rows), tuple(cols))
        # the factor is finite by construction (a cached Cholesky factor); checking its
        # millions of entries again on every solve cost as much as the solve
        rhs = -pulls[0] if len(pulls) == 1 else -np.column_stack(pulls)
        solution = sla.cho_solve(factor, rhs, check_finite=False).reshape(len(pulls[0]), -1)
        for k, out in enumerate(outs):
            grid = out[:, c].reshape(nu, nv)
            grid[np.ix_(rows, cols)] = solution[:, k].reshape(rows.size, cols.size)
    return [(out @ frame).reshape(shape) for out in outs]


def apply_stiffness(basis_u, basis_v, tension, rigidity, net):
    """K net (nu, nv, 3) by the Kronecker terms: patch_energy(a, b) is the sum of
    a * apply_stiffness(b), and a few of these serve many energies."""
    out = np.zeros_like(np.asarray(net, dtype=float))
    for k, A, B in _terms(basis_u, basis_v, tuple(tension), tuple(rigidity)):
        for c in range(3):
            out[:, :, c] += k * (A @ net[:, :, c] @ B.T)
    return out


def patch_energy(basis_u, basis_v, tension, rigidity, a, b):
    """The bilinear form of eq. (15) between nets ``a`` and ``b`` (nu, nv, 3):
    sum over x, y, z of a^T K b, by the Kronecker terms (K is never formed)."""
    total = 0.0
    for k, A, B in _terms(basis_u, basis_v, tuple(tension), tuple(rigidity)):
        for c in range(3):
            total += k * float(np.sum(a[:, :, c] * (A @ b[:, :, c] @ B.T)))
    return total
