# SPDX-License-Identifier: GPL-3.0-or-later
"""The spring fit at fixed correspondences as a linear smoother, and GCV.

With frozen weights the positions of the control points decouple by
coordinate, and the static equilibrium of the D-NURBS surface with a spring
of constant c from each data point d_i to its material point (u_i, v_i)
(eq. 19, §7.4) is

    (K + c BᵀB) P = c Bᵀ D                        (K of eq. 16, position block)

with B (n, ncp) the collocation matrix and D (n, 3) the data. The fitted
points are Ŝ = H(c) D with the influence ("hat") matrix

    H(c) = c B (K + c BᵀB)⁻¹ Bᵀ                   (n, n), symmetric, 0 <= H <= I.

Generalized cross-validation (Craven and Wahba 1979; footnote 5 of the paper)
chooses c by minimizing

    V(c) = (|D - Ŝ|² / 3n) / (1 - tr H(c) / n)²

(the three coordinates share H). tr H is computed exactly from one
generalized eigendecomposition of the pencil (BᵀB, K + BᵀB) when the net is
small enough, else estimated by Hutchinson's method with Rademacher probes
(the same probes for every c, so V is smooth in c).
"""

import numpy as np

EXACT_LIMIT = 1600  # control points up to which tr H is exact (dense ncp x ncp eigenproblem)


class LinearSmoother:
    """H(c) for one set of correspondences.

    K: scipy.sparse (ncp, ncp) scalar stiffness; B: scipy.sparse (n, ncp);
    D: (n, 3) data. trace: "exact", "hutchinson" or "auto"; probes: Hutchinson
    sample size; seed: its random generator's seed.
    """

    def __init__(self, K, B, D, trace="auto", probes=32, seed=0):
        import scipy.sparse as sp
        if trace not in ("auto", "exact", "hutchinson"):
            raise ValueError("gcv_trace: must be 'auto', 'exact' or 'hutchinson', got %r" % (trace,))
        self.K = sp.csc_matrix(K)
        self.B = sp.csr_matrix(B)
        self.D = np.asarray(D, float)
        self.n, self.ncp = self.B.shape
        self.C = sp.csc_matrix(self.B.T @ self.B)
        # The smoother reproduces constants (they cost no energy), so the data
        # may be centred; |D - Ŝ|² then follows from (ncp, ncp) products only.
        Dc = self.D - self.D.mean(axis=0)
        self.BtD = self.B.T @ Dc
        self.DtD = float(np.sum(Dc * Dc))
        # Scales that make K and C comparable (their mean diagonals).
        self.k_scale = float(self.K.diagonal().mean()) or 1.0
        self.c_scale = float(self.C.diagonal().mean()) or 1.0
        if trace == "auto":
            trace = "exact" if self.ncp <= EXACT_LIMIT else "hutchinson"
        self.method = trace
        self.probes = int(probes)
        if trace == "exact":
            self._eigen()
        else:
            rng = np.random.default_rng(seed)
            W = rng.choice((-1.0, 1.0), size=(self.n, self.probes))
            self._Z = self.B.T @ W  # zᵀ A⁻¹ z = wᵀ B A⁻¹ Bᵀ w

    def describe(self):
        if self.method == "exact":
            return "exact (generalized eigendecomposition, %d control points)" % self.ncp
        return "Hutchinson estimator (%d Rademacher probes)" % self.probes

    # -- exact path
    def _eigen(self):
        import scipy.linalg as la
        Kh = self.K.toarray() / self.k_scale
        Ch = self.C.toarray() / self.c_scale
        try:
            mu, X = la.eigh(Ch, Kh + Ch)
        except la.LinAlgError:
            raise ValueError("points: the data do not determine a surface (their parameters are collinear)") \
                from None
        self._mu = np.clip(mu, 0.0, 1.0)
        self._X = X
        self._XtBtD = X.T @ self.BtD

    def _t(self, c):
        return c * self.c_scale / self.k_scale

    # -- the smoother
    def poles(self, c):
        """Control point positions P (ncp, 3) at spring constant c."""
        return self._centred_poles(c) + self.D.mean(axis=0)

    def _centred_poles(self, c):
        if self.method == "exact":
            t = self._t(c)
            d = t / (1.0 - self._mu + t * self._mu)
            return self._X @ (d[:, None] * self._XtBtD) / self.c_scale
        return self._factor(c).solve(c * self.BtD)

    def fitted(self, c):
        """Ŝ = H(c) D, the fitted material points (n, 3)."""
        return self.B @ self.poles(c)

    def rss(self, c):
        """|D - Ŝ|² = |D|² - 2 <BᵀD, P> + <P, C P> (centred data, P the poles),
        or from the residuals themselves when that difference cancels."""
        P = self._centred_poles(c)
        r2 = self.DtD - 2.0 * float(np.sum(self.BtD * P)) + float(np.sum(P * (self.C @ P)))
        if r2 > 1e-6 * self.DtD:
            return r2
        r = self.D - self.fitted(c)
        return float(np.sum(r * r))

    def trace(self, c):
        """tr H(c), the effective number of parameters per coordinate."""
        if self.method == "exact":
            t = self._t(c)
            return float(np.sum(t * self._mu / (1.0 - self._mu + t * self._mu)))
        Y = self._factor(c).solve(self._Z)
        return float(c * np.sum(self._Z * Y) / self.probes)

    def gcv(self, c):
        """V(c): (mean squared residual) / (1 - tr H / n)²."""
        rss = self.rss(c) / (3 * self.n)
        denom = 1.0 - self.trace(c) / self.n
        if denom <= 1e-12:
            return 1e300  # interpolation: no degrees of freedom left to judge by
        return rss / denom ** 2

    def _factor(self, c):
        import scipy.sparse.linalg as sla
        A = (self.K + c * self.C).tocsc()
        try:
            return sla.splu(A)
        except RuntimeError:
            raise ValueError("points: the data do not determine a surface (singular system at c = %g)" % c) \
                from None


def choose_c(smoother, log10_range=(-8.0, 10.0), step=0.5):
    """Minimize V(c) over c = t k/γ, t in 10^log10_range: a grid, then Brent.

    Returns dict c, score, edf (tr H), at_bound (the minimum lies at an end of
    the range: the data ask for interpolation or for the stiffest sheet).
    """
    from scipy.optimize import minimize_scalar
    scale = smoother.k_scale / smoother.c_scale
    grid = np.arange(log10_range[0], log10_range[1] + 1e-9, step)
    scores = np.array([smoother.gcv(scale * 10.0 ** g) for g in grid])
    if not np.any(np.isfinite(scores)):
        raise ValueError("gcv: no spring constant gives a finite score for these data")
    i = int(np.nanargmin(scores))
    best_log, best = grid[i], scores[i]
    if 0 < i < len(grid) - 1:
        res = minimize_scalar(lambda g: smoother.gcv(scale * 10.0 ** g), bounds=(grid[i - 1], grid[i + 1]),
                              method="bounded", options={"xatol": 1e-3})
        if res.fun <= best:
            best_log, best = float(res.x), float(res.fun)
    c = scale * 10.0 ** best_log
    return {"c": float(c), "score": float(best), "edf": smoother.trace(c),
            "at_bound": bool(i == 0 or i == len(grid) - 1)}
