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
import scipy.sparse as sp
import scipy.sparse.linalg as spla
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
        free poles (they couple the coordinates).
    The free unknowns and the plane constraints form one symmetric KKT system.
    """
    poles = np.asarray(poles, dtype=float)
    free = np.flatnonzero(~np.asarray(fixed))
    held = np.flatnonzero(np.asarray(fixed))
    nf = free.size
    if nf == 0:
        return poles.copy()
    Kff = K[np.ix_(free, free)]
    rhs = -(K[np.ix_(free, held)] @ poles[held])           # (nf, 3)
    position = {int(i): k for k, i in enumerate(free)}
    rows, cols, vals, b = [], [], [], []
    for r, (index, normal, offset) in enumerate(planes):
        k = position[int(index)]
        for c in range(3):
            rows.append(r)
            cols.append(3 * k + c)
            vals.append(float(normal[c]))
        b.append(float(offset))
    H = sp.kron(sp.csr_matrix(Kff), sp.identity(3), format="csr")   # unknowns (pole, coord)
    if b:
        C = sp.csr_matrix((vals, (rows, cols)), shape=(len(b), 3 * nf))
        A = sp.bmat([[H, C.T], [C, None]], format="csc")
        f = np.r_[rhs.ravel(), b]
    else:
        A, f = H.tocsc(), rhs.ravel()
    x = spla.spsolve(A, f)
    out = poles.copy()
    out[free] = x[:3 * nf].reshape(nf, 3)
    return out
