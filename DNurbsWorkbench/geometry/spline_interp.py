# SPDX-License-Identifier: GPL-3.0-or-later
"""B-spline interpolation along the blend's length (one direction of the net).

A blend is sampled at cross-section parameters t_k; every row of section control
points is interpolated along t with the same basis, so the whole net shares one
knot vector.  Both clamped (open chains) and periodic (closed rims) splines are
produced in OpenCASCADE's conventions, ready for ``buildFromPolesMultsKnots``.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.interpolate import BSpline


@dataclass
class SplineBasis:
    """A 1-D B-spline space.

    degree : int.
    knots : (n + degree + 1,) full (extended, for periodic) knot vector as scipy uses.
    count : int, number of independent poles n.
    periodic : bool; for periodic bases pole i + n is pole i.
    """
    degree: int
    knots: np.ndarray
    count: int
    periodic: bool

    @property
    def domain(self):
        p = self.degree
        if self.periodic:
            return float(self.knots[p]), float(self.knots[p + self.count])
        return float(self.knots[p]), float(self.knots[self.count])

    def matrix(self, params, sparse=False):
        """(len(params), count) basis matrix at ``params`` (periodic: folded); dense,
        or with ``sparse`` a scipy.sparse matrix (CSC periodic, CSR open)."""
        params = np.atleast_1d(np.asarray(params, dtype=float))
        if self.periodic:
            lo, hi = self.domain
            params = lo + np.mod(params - lo, hi - lo)
        if not sparse:
            return self._dense(params)
        if self.periodic:
            return _nonzeros_csc(self._dense(params))
        return BSpline.design_matrix(params, self.knots, self.degree, extrapolate=True).tocsr()

    def _dense(self, params):
        """The dense matrix by evaluating a spline whose coefficients are the identity:
        the same de Boor values as design_matrix (each entry is one basis value times
        1, plus zeros), without building and converting a sparse matrix, which costs
        several times more at the sizes the blends use."""
        columns = len(self.knots) - self.degree - 1
        full = BSpline.construct_fast(self.knots, np.eye(columns), self.degree,
                                      extrapolate=True)(params)
        if not self.periodic:
            return full
        # pole i + count is pole i: fold the wrapped columns onto the first ones
        # (count > degree, so each column receives at most one other)
        out = full[:, :self.count].copy()
        out[:, :columns - self.count] += full[:, self.count:]
        return out

    def occ_knots(self):
        """(knots, multiplicities) lists in OpenCASCADE's form."""
        p = self.degree
        return compress_knots(self.knots[p:p + self.count + 1] if self.periodic else self.knots)


def _nonzeros_csc(dense):
    """CSC of the nonzeros of the folded periodic ``dense`` matrix: the same entries,
    values and order as design_matrix folded by a sparse product (which drops the
    zero sums), so the sparse LU factors the same matrix, without building and
    multiplying two sparse matrices and converting them (a quarter of the time)."""
    nz = dense.T != 0.0
    indptr = np.zeros(dense.shape[1] + 1, dtype=np.int32)
    np.cumsum(nz.sum(axis=1), out=indptr[1:])
    return sp.csc_matrix((dense.T[nz], np.nonzero(nz)[1].astype(np.int32), indptr),
                         shape=dense.shape)


def compress_knots(knots):
    """(distinct values, multiplicities) of a non-decreasing knot sequence."""
    values, mults = [], []
    for k in knots:
        if values and abs(k - values[-1]) <= 1e-14 * max(1.0, abs(k)):
            mults[-1] += 1
        else:
            values.append(float(k))
            mults.append(1)
    return values, mults


def interpolation_basis(params, degree, periodic=False, period=None):
    """Basis whose collocation at ``params`` (increasing, (N,)) is well posed.

    Open: clamped knots from parameter averaging (The NURBS Book eq. 9.8).
    Periodic: ``params`` hold one period (the first N samples, period ``period``);
    knots are placed at the samples for odd degree, midway for even degree
    (Schoenberg-Whitney), extended periodically.
    """
    params = np.asarray(params, dtype=float)
    n = len(params)
    p = degree
    if periodic:
        if n < p + 1:
            raise ValueError("need at least degree + 1 samples for a periodic spline")
        base = params.copy() if p % 2 else 0.5 * (params + np.roll(params, -1) +
                                                  np.r_[np.zeros(n - 1), period])
        base = np.sort(base)
        full = np.concatenate([base[-p:] - period, base, base[:p + 1] + period])
        return SplineBasis(p, full, n, True)
    if n < p + 1:
        raise ValueError("need at least degree + 1 samples")
    # the averages params[j:j + p].mean(), j = 1 .. n - p - 1, summed in the same order
    total = params[1:n - p].copy()
    for k in range(1, p):
        total += params[1 + k:n - p + k]
    inner = total / p
    knots = np.concatenate([[params[0]] * (p + 1), inner, [params[-1]] * (p + 1)])
    return SplineBasis(p, knots, n, False)


# samples from which a sparse LU of the (banded) collocation matrix beats a dense solve
SPARSE_FROM = 24


def interpolate(basis, params, values):
    """Poles (count, ...) whose spline passes through ``values`` (N, ...) at ``params``."""
    values = np.asarray(values, dtype=float)
    shape = values.shape
    flat = values.reshape(shape[0], -1)
    if shape[0] < SPARSE_FROM:
        poles = np.linalg.solve(basis.matrix(params), flat)
    else:
        poles = spla.splu(basis.matrix(params, sparse=True).tocsc()).solve(flat)
    return poles.reshape((basis.count,) + shape[1:])
