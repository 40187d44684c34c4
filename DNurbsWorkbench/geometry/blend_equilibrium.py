# SPDX-License-Identifier: GPL-3.0-or-later
"""Static equilibrium of a blend net, from the Kronecker structure of its stiffness.

With frozen unit weights and uniform densities the stiffness of eq. (15) splits
by direction (patch_energy.py does the same for the corner patches):

    K = a11 (K1_u x M_v) + a22 (M_u x K1_v)
        + b11 (K2_u x M_v) + b12 (K1_u x K1_v) + b22 (M_u x K2_v),

M, K1, K2 the 1-D Gram matrices of the basis and its first and second
derivatives.  Along u the basis is the blend's (degree 5, clamped or periodic,
hundreds of poles on long rims), across v the section basis (8 poles).  The
held rows of the net (the continuity data, dnurbs_blend.fixed_rows) are whole
columns j of the grid, so the free poles are every i times the free columns J:
their stiffness is sum c (A x B[J, J]), banded along u, and the held poles'
pull is sum c A X B[:, J].  Extra linear rows (tangent planes across a chain's
joints) couple x, y and z and join as Lagrange multipliers.

The compiled solver reaches the same minimum (its ``relax`` with dt = 1e3 is one
implicit step) but assembles K by quadrature over the whole net, which costs
tens of milliseconds on a rim; this costs about one.  Tests compare the result
with the solver's assembled matrices and reduction (test_dnurbs_blend.py).
"""

from functools import lru_cache

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.interpolate import BSpline


class NotSolvable(ArithmeticError):
    """The equilibrium system is singular (redundant or contradictory rows)."""


def _extended_knots(knots, degree, periodic):
    """(scipy knot vector, number of independent poles, pole shift) of the solver's
    convention: the full vector for open bases, the n + 1 flat knots of one period
    otherwise.  Extended basis j is pole (j - shift) mod n: as in OpenCASCADE, the
    first span of positive length uses poles 0..degree, so a first knot of
    multiplicity m (a closed chain starting at a joint) shifts the numbering by
    m - 1."""
    t = np.asarray(knots, dtype=float)
    if not periodic:
        return t, len(t) - degree - 1, 0
    n, period = len(t) - 1, t[-1] - t[0]
    full = np.concatenate([t[n - degree:n] - period, t, t[1:degree + 1] + period])
    first = int(np.count_nonzero(np.abs(t - t[0]) <= 1e-14 * max(1.0, abs(period))))
    return full, n, first - 1


def _derivative_map(t, degree):
    """Sparse C with N'_{., degree} = N_{., degree - 1} C (the derivative recurrence)."""
    rows = len(t) - degree            # basis functions of degree - 1
    cols = len(t) - degree - 1
    r, c, v = [], [], []
    for i in range(cols):
        left = t[i + degree] - t[i]
        right = t[i + degree + 1] - t[i + 1]
        if left > 0:
            r.append(i), c.append(i), v.append(degree / left)
        if right > 0:
            r.append(i + 1), c.append(i), v.append(-degree / right)
    return sp.csr_matrix((v, (r, c)), shape=(rows, cols))


def gram_matrices(knots, degree, periodic=False):
    """(M, K1, K2) sparse (n, n): integrals over the domain of N_i N_j, N_i' N_j',
    N_i'' N_j'' for the basis given as the solver takes it (see _extended_knots)."""
    return _gram(tuple(float(k) for k in knots), int(degree), bool(periodic))


@lru_cache(maxsize=32)
def _gram(knots, degree, periodic):
    # cached: every blend shares the section basis, and blends of equal edges their u basis
    t, n, shift = _extended_knots(knots, degree, periodic)
    lo, hi = t[degree], t[len(t) - degree - 1]
    nodes, weights = np.polynomial.legendre.leggauss(degree + 1)   # exact for degree 2p
    spans = np.unique(t[(t >= lo) & (t <= hi)])
    a, b = spans[:-1], spans[1:]
    x = (0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * nodes[None, :]).ravel()
    w = (0.5 * (b - a)[:, None] * weights[None, :]).ravel()
    design = [BSpline.design_matrix(x, t, degree - k, extrapolate=True).tocsr()
              for k in range(3)]
    c1 = _derivative_map(t, degree)
    c2 = _derivative_map(t, degree - 1)
    values = [design[0], design[1] @ c1, design[2] @ c2 @ c1]
    if periodic:
        extended = np.arange(len(t) - degree - 1)
        fold = sp.csr_matrix((np.ones(extended.size), (extended, (extended - shift) % n)),
                             shape=(extended.size, n))
        values = [m @ fold for m in values]
    weight = sp.diags(w)
    return tuple((m.T @ weight @ m).tocsr() for m in values)


def stiffness_terms(u_gram, v_gram, tension, rigidity):
    """[(coefficient, A_u, B_v)] with K = sum c (A_u x B_v) (eq. 15)."""
    Mu, K1u, K2u = u_gram
    Mv, K1v, K2v = v_gram
    a11, a22 = tension
    b11, b12, b22 = rigidity
    out = [(b11, K2u, Mv), (b12, K1u, K1v), (b22, Mu, K2v)]
    if a11 or a22:
        out += [(a11, K1u, Mv), (a22, Mu, K1v)]
    return [(c, A, B) for c, A, B in out if c]


# free unknowns up to which dense linear algebra beats scipy.sparse's overhead
DENSE_LIMIT = 400


def solve_static(terms, net, held, extra=None):
    """The free poles of ``net`` at the minimum of 1/2 p^T K p.

    terms : from ``stiffness_terms``; net : (count, nv, 3) start net whose
    columns ``held`` (v indices) are kept; extra : (A, b) linear rows
    A p + b = 0 in the solver's layout (4 dofs [x, y, z, w] per pole, row-major),
    on free poles only.  Returns (net (count, nv, 3), residual): the largest
    equilibrium residual relative to the largest force.
    """
    count, nv, _ = net.shape
    held = set(held)
    free = np.array([j for j in range(nv) if j not in held])
    X = np.array(net, dtype=float)
    X[:, free] = 0.0
    dense = count * free.size <= DENSE_LIMIT
    parts = []
    for c, A, B in terms:
        B = B.toarray()
        parts.append((c, A.toarray() if dense else A, B[np.ix_(free, free)], B[:, free]))
    # the held poles' pull on the free ones, all three coordinates at once
    pull = np.zeros((count, free.size, 3))
    for c, A, _, B_free in parts:
        AX = (A @ X.reshape(count, -1)).reshape(count, nv, 3)
        pull += c * np.einsum("ivk,vj->ijk", AX, B_free)
    pulls = [pull[:, :, k].ravel() for k in range(3)]
    if dense:
        Kff = sum(c * np.kron(A, Bff) for c, A, Bff, _ in parts)
    else:
        Kff = sum(c * sp.kron(A, sp.csr_matrix(Bff)) for c, A, Bff, _ in parts).tocsc()
    if extra is None or extra[0].shape[0] == 0:
        sol, residual = _solve_free(Kff, pulls, dense)
    else:
        sol, residual = _solve_with_rows(Kff, pulls, extra, count, nv, free, dense)
    scale = max(max(np.abs(p).max() for p in pulls), 1e-300)
    out = np.array(net, dtype=float)
    for k in range(3):
        out[:, free, k] = sol[k].reshape(count, free.size)
    return out, float(residual / scale)


def _solve_free(Kff, pulls, dense):
    """Kff x = -pull for each coordinate (Kff symmetric positive definite); returns
    the solutions and the largest residual."""
    try:
        if dense:
            sol = list(np.linalg.solve(Kff, -np.column_stack(pulls)).T)
        else:
            lu = spla.splu(Kff)
            sol = [lu.solve(-p) for p in pulls]
    except (RuntimeError, np.linalg.LinAlgError) as exc:
        raise NotSolvable(str(exc)) from None
    return sol, max(np.abs(Kff @ x + p).max() for x, p in zip(sol, pulls))


def _solve_with_rows(Kff, pulls, extra, count, nv, free, dense):
    """The minimum under extra linear rows, by Lagrange multipliers (the rows couple
    the coordinates, so the three coordinates are solved together); returns the
    solution and the residual of the whole system."""
    A_e, b_e = extra
    A_e = sp.coo_matrix(A_e)
    nf = count * free.size
    pole, coord = A_e.col // 4, A_e.col % 4
    i, j = pole // nv, pole % nv
    slot = -np.ones(nv, dtype=int)
    slot[free] = np.arange(free.size)
    if (coord == 3).any() or (slot[j] < 0).any():
        raise NotSolvable("a linear row acts on a held pole or a weight")
    cols = coord * nf + i * free.size + slot[j]
    C = sp.csr_matrix((A_e.data, (A_e.row, cols)), shape=(A_e.shape[0], 3 * nf))
    rhs = np.concatenate(pulls + [np.asarray(b_e, dtype=float)])
    # sparse even when small: the multipliers' rows make the system three times
    # larger and indefinite, where a dense solve costs milliseconds
    K3 = sp.block_diag([sp.csr_matrix(Kff) if dense else Kff] * 3)
    kkt = sp.bmat([[K3, C.T], [C, None]]).tocsc()
    try:
        x = spla.splu(kkt).solve(-rhs)
    except RuntimeError as exc:
        raise NotSolvable(str(exc)) from None
    if not np.all(np.isfinite(x)):
        raise NotSolvable("the equilibrium system is singular")
    return [x[k * nf:(k + 1) * nf] for k in range(3)], np.abs(kkt @ x + rhs).max()
