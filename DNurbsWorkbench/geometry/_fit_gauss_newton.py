# SPDX-License-Identifier: GPL-3.0-or-later
"""Fast convergence of the nearest-point spring fit: Gauss-Newton steps.

The spring fit of §7.4 minimizes, over the poles P (ncp, 3) and the
material points u_i of the data d_i,

    E(P, u) = ½ Σ_x P_xᵀ K P_x + ½ c Σ |s(u_i; P) - d_i|²      (eqs. 15, 16, 19)

Relaxing at fixed u_i and re-projecting (the Simulation's isotropic springs,
`_fit_relax.SpringFit`) lowers E at every round but crawls: the surface
slides along itself a little per round. Linearizing s in P and in u_i and
minimizing over each δu_i first leaves springs that act only across the
surface, through M_i = I - J_f (J_fᵀ J_f)⁻¹ J_fᵀ, J_f the tangents s_u, s_v
of the parameters of u_i that are free (inside: M_i = n nᵀ; on an edge of the
domain: everything but the edge tangent; at a corner: I). That is Gauss-Newton
on E, known in fitting as tangent distance minimization (Wang, Pottmann and
Liu, ACM TOG 25(2), 2006). A Levenberg-Marquardt parameter ε adds a spring
ε c along the surface, towards the current material point: ε = 1 is exactly
one round of the isotropic alternation (always descends), ε -> 0 is
Gauss-Newton. ε is kept >= 0.01 (a proximal term: the material points slide
at most about a hundred times farther per step than in the alternation; pure
Gauss-Newton overshoots along the ill-conditioned valley of sliding near free
edges), and each step is accepted only if E falls.

Both methods have the same fixed points (at a nearest point d_i - s_i lies in
the range of M_i), so the result is handed to the Simulation for the final
equilibrium with nearest-point springs (`approximate` in `_fit_relax`).
"""

import numpy as np

from ._fit_input import FitError
from ._fit_spatial import cell_sums, closest_points, collocation_matrix, project_from

# ε never falls below EPS_MIN: a proximal term that keeps each slide modest
# (pure Gauss-Newton slides far along an ill-conditioned valley near free edges).
EPS_START, EPS_MIN = 1e-2, 1e-2
INNER_PASSES = 8


class Tangents:
    """What a step needs of the surface at the data's material points, from
    a projection dict: the unit normal and unit tangents, and the first
    fundamental form G = JᵀJ (J = [s_u s_v]) with its inverse.

    Computed once per step: the inner passes of a step only change which
    parameters are held (bound) and the poles."""

    def __init__(self, proj):
        self.su, self.sv = su, sv = proj["du"], proj["dv"]
        self.uv = proj["params"]
        self.normal, self.has_normal = _unit(np.cross(su, sv))
        self.tu, self.has_tu = _unit(su)
        self.tv, self.has_tv = _unit(sv)
        g00, g01, g11 = (np.einsum("ix,ix->i", a, b) for a, b in ((su, su), (su, sv), (sv, sv)))
        det = g00 * g11 - g01 * g01
        # G⁻¹ = [[g11, -g01], [-g01, g00]] / det where G is invertible, else 0.
        scale = _safe_inverse(det)
        self.G_inv = (g11 * scale, -g01 * scale, g00 * scale)
        self.inv_g00, self.inv_g11 = _safe_inverse(g00), _safe_inverse(g11)

    def projectors(self, bound):
        """M_i = alpha_i I + beta_i v_i v_iᵀ: the springs' directions after
        eliminating the free parameters, as (alpha (n,), beta (n,), v (n, 3)).

        bound (n,) flags the fixed parameters (1: u, 2: v, 3: both). Inside,
        M_i = n nᵀ; on an edge only the free parameter's tangent t is
        eliminated, M_i = I - t tᵀ; at a corner (or where the tangents
        degenerate) M_i = I. Kept as scalars and one vector per point: the
        (n, 3, 3) matrices would cost more to build than the products they feed.
        """
        inside = (bound == 0) & self.has_normal
        v_free = (bound == 1) & self.has_tv  # u held: only s_v is eliminated
        u_free = (bound == 2) & self.has_tu
        alpha = np.where(inside, 0.0, 1.0)
        beta = inside - (v_free | u_free).astype(float)
        v = np.where(inside[:, None], self.normal, np.where(v_free[:, None], self.tv, self.tu))
        return alpha, beta, v

    def slide(self, bound, moved, points):
        """Where the linearized step slides the material points: (flags (n,)
        of the free parameters it would push outside [0, 1] (1: u, 2: v), the
        slid parameters u_i + δu_i (n, 2) clipped to the domain).

        δu_i minimizes |s_i + J δu_i - d_i|² over the free parameters, with s_i
        the material point moved by the step. Eliminating δu_i assumes the
        material point may slide anywhere; near an edge of the sheet it may
        not, so such a parameter is held for the step (an active set, like the
        bounds of the Newton projection). moved: (n, 3).
        """
        r = moved - points
        g0, g1 = np.einsum("ix,ix->i", self.su, r), np.einsum("ix,ix->i", self.sv, r)
        i00, i01, i11 = self.G_inv
        inside = bound == 0
        du = np.where(inside, -(i00 * g0 + i01 * g1), np.where(bound == 2, -g0 * self.inv_g00, 0.0))
        dv = np.where(inside, -(i01 * g0 + i11 * g1), np.where(bound == 1, -g1 * self.inv_g11, 0.0))
        new = self.uv + np.column_stack([du, dv])
        out = np.zeros(len(new), dtype=int)
        for d, flag in ((0, 1), (1, 2)):
            leaving = ((bound & flag) == 0) & ((new[:, d] < 0.0) | (new[:, d] > 1.0))
            out |= np.where(leaving, flag, 0)
        return out, np.clip(new, 0.0, 1.0)


def _safe_inverse(x):
    """1 / x where x > 0, else 0 (n,)."""
    ok = x > 0
    return np.where(ok, 1.0, 0.0) / np.where(ok, x, 1.0)


def _unit(x):
    """(x / |x| with zero rows kept zero (n, 3), |x| > 0 (n,))."""
    length = np.sqrt(np.einsum("ix,ix->i", x, x))
    ok = length > 0
    return x / np.where(ok, length, 1.0)[:, None], ok


def apply_projector(alpha, beta, v, r):
    """(alpha I + beta v vᵀ) r for each point: (n, 3)."""
    return alpha[:, None] * r + (beta * np.einsum("ix,ix->i", v, r))[:, None] * v


class NormalSystem:
    """The step's normal equations, assembled per knot-span cell.

    Minimizes ½ Σ_x P_xᵀ K P_x + ½ c Σ (B_i P - y_i)ᵀ Q_i (B_i P - y_i) with
    Q_i = a_i I + b_i v_i v_iᵀ (springs of stiffness c across, ε c along
    the surface: see `_step`). Unknowns: dof 3 a + x.

    The per-cell sums Σ (R_i R_iᵀ) ⊗ Q_i are compiled (`cell_sums`, one pass
    over the data; in numpy they took most of a step). With the poles in
    row order the matrix is banded (half bandwidth 3 (p_u n_v + p_v) + 2),
    and a banded Cholesky factorization (LAPACK pbtrf) needs neither sorting
    nor fill-reducing orderings: for a 25x25 bicubic net it is 5x faster
    than assembling a CSC matrix and a sparse LU. Nets whose band would cost
    more than BAND_LIMIT flops (n bw², about 60x60 poles) use the sparse LU.
    """

    BAND_LIMIT = 2e9
    LOW_RANK_LIMIT = 64

    def __init__(self, K, threads=1):
        import scipy.sparse as sp
        self.threads = threads
        self.K3 = sp.kron(sp.csr_matrix(K), sp.identity(3), format="csr")
        self.ndof = self.K3.shape[0]
        k3 = self.K3.tocoo()
        self._k3_upper = [x[k3.col >= k3.row] for x in (k3.row, k3.col, k3.data)]
        bw = int(np.max(k3.col - k3.row, initial=0))
        self.banded = self.ndof * (bw + 1) ** 2 <= self.BAND_LIMIT
        self._base = None  # the last factorization (Factorization)

    def solve(self, cp, R, a, b, v, Qy, c):
        """Poles (ncp, 3) minimizing the step's quadratic model.

        cp, R (n, nloc): collocation rows; a, b (n,), v (n, 3):
        Q_i = a_i I + b_i v_i v_iᵀ; Qy (n, 3): Q_i y_i.

        A step solves again when a few points are held at an edge: with the
        same rows and c and at most LOW_RANK_LIMIT springs changed since the
        last factorization, the change is a low-rank update of it (Woodbury)
        instead of a new assembly and factorization."""
        base = self._base
        if base is not None and base.cp is cp and base.R is R and base.c == c:
            changed = base.changed(a, b, v, Qy)
            if len(changed) <= self.LOW_RANK_LIMIT:
                try:
                    return self._updated(base, changed, a, b, v, Qy).reshape(-1, 3)
                except np.linalg.LinAlgError:
                    pass  # the updated system is singular to round-off: factor it afresh
        cells, blocks, rhs = cell_sums(cp, R, a, b, v, Qy, self.ndof // 3, self.threads)
        dofs = (3 * cells[:, :, None] + np.arange(3)).reshape(len(cells), -1)
        n = self.ndof
        rhs = c * np.bincount(dofs.ravel(), weights=rhs.ravel(), minlength=n)
        rows = np.broadcast_to(dofs[:, :, None], blocks.shape).ravel()
        cols = np.broadcast_to(dofs[:, None, :], blocks.shape).ravel()
        factor = self._factor_banded(rows, cols, c * blocks.ravel()) if self.banded else \
            self._factor_sparse(rows * n + cols, c * blocks.ravel())
        self._base = Factorization(cp, R, c, a, b, v, Qy, rhs, factor)
        return factor(rhs).reshape(-1, 3)

    def _factor_banded(self, rows, cols, values):
        """H⁻¹ as a function (banded Cholesky): H = K ⊗ I₃ + the cells' blocks
        (entries rows, cols, values), its upper band stored as LAPACK's
        ab[bw + i - j, j] = H[i, j]."""
        import scipy.linalg as la
        n = self.ndof
        kr, kc, kv = self._k3_upper
        upper = cols >= rows
        r, cl = np.concatenate([rows[upper], kr]), np.concatenate([cols[upper], kc])
        bw = int(np.max(cl - r, initial=0))
        ab = np.bincount((bw + r - cl) * n + cl, weights=np.concatenate([values[upper], kv]),
                         minlength=(bw + 1) * n).reshape(bw + 1, n)
        try:
            cb = la.cholesky_banded(ab, lower=False, overwrite_ab=True, check_finite=False)
        except la.LinAlgError:
            raise FitError("points: the data do not hold the surface in place (singular fitting system)") from None
        return lambda rhs: la.cho_solve_banded((cb, False), rhs, check_finite=False)

    def _factor_sparse(self, flat, values):
        """H⁻¹ as a function (sparse LU)."""
        import scipy.sparse as sp
        import scipy.sparse.linalg as sla
        n = self.ndof
        H = sp.csc_matrix((values, (flat // n, flat % n)), shape=(n, n)) + self.K3
        try:
            return sla.splu(H.tocsc()).solve
        except RuntimeError:
            raise FitError("points: the data do not hold the surface in place (singular fitting system)") from None

    def _updated(self, base, k, a, b, v, Qy):
        """The solution after the springs of points k changed:
        (H + U C Uᵀ)⁻¹ (r + Δr) = y - Z (I + C Uᵀ Z)⁻¹ C Uᵀ y, with y = H⁻¹ (r + Δr),
        Z = H⁻¹ U, U (ndof, 3 m) the points' collocation rows ⊗ I₃, C = c ΔQ (3 m, 3 m)."""
        m, c = len(k), base.c
        rhs = base.rhs.copy()
        if m == 0:
            return base.factor(rhs)
        U = np.zeros((self.ndof, 3 * m))
        columns = 3 * np.arange(m)[:, None]
        for x in range(3):
            U[3 * base.cp[k] + x, columns + x] = base.R[k]
        dQ = _q_matrices(a[k], b[k], v[k]) - _q_matrices(base.a[k], base.b[k], base.v[k])
        C = np.zeros((3 * m, 3 * m))
        for j in range(m):
            C[3 * j:3 * j + 3, 3 * j:3 * j + 3] = c * dQ[j]
        rhs += c * (U @ (Qy[k] - base.Qy[k]).ravel())
        y, Z = base.factor(rhs), base.factor(U)
        S = np.eye(3 * m) + C @ (U.T @ Z)
        return y - Z @ np.linalg.solve(S, C @ (U.T @ y))


class Factorization:
    """A factored step system and the springs it was assembled from."""

    def __init__(self, cp, R, c, a, b, v, Qy, rhs, factor):
        self.cp, self.R, self.c = cp, R, c
        self.a, self.b, self.v, self.Qy = a, b, v, Qy
        self.rhs, self.factor = rhs, factor

    def changed(self, a, b, v, Qy):
        """Indices of the points whose springs differ from the factored ones."""
        differ = (a != self.a) | (b != self.b) | np.any(v != self.v, axis=1) | np.any(Qy != self.Qy, axis=1)
        return np.flatnonzero(differ)


def _q_matrices(a, b, v):
    """Q = a I + b v vᵀ (m, 3, 3)."""
    return a[:, None, None] * np.eye(3) + b[:, None, None] * v[:, :, None] * v[:, None, :]


def energy(K, P, distances, c):
    """E = ½ Σ_x P_xᵀ K P_x + ½ c Σ dist²."""
    return 0.5 * float(np.sum(P * (K @ P))) + 0.5 * c * float(np.sum(distances ** 2))


def gauss_newton(model, params, points, K, c, max_iterations, tolerance, size, threads=1, nearest=False):
    """Levenberg-Marquardt / Gauss-Newton on E from (model, params).

    Above its floor, ε follows the gain ratio ρ = (actual decrease) /
    (decrease of the step's quadratic model), as in Nielsen's rule (Madsen,
    Nielsen and Tingleff, "Methods for non-linear least squares problems",
    2004), and grows while a slide would exceed half a knot span.
    Stops when the data's distances to the surface settle (`shape_settled`)
    or E falls by less than tolerance x E. nearest: params are already the
    data's nearest points on model (only polished by Newton; otherwise the
    whole surface is searched from them). Returns (model, projection dict,
    iterations, converged, energy history).
    """
    system = NormalSystem(K, threads)
    model = model.copy()
    P = model.poles.reshape(-1, 3)
    proj = project_from(model, points, params, threads=threads) if nearest else \
        closest_points(model, points, previous=params, threads=threads)
    E = energy(K, P, proj["distance"], c)
    history = [E]
    eps, nu, converged, it = EPS_START, 2.0, False, 0
    max_slide = 0.5 * min(1.0 / len(model.spans(0)), 1.0 / len(model.spans(1)))
    held = np.zeros(len(points), dtype=proj["bound"].dtype)
    for it in range(1, max_iterations + 1):
        # Points held at an edge in the last step most likely need it again.
        bound = proj["bound"] | held
        P_new, moved_s, slid, bound, eps, quadratic = _step(system, proj, bound, points, eps, c, max_slide)
        # The quadratic model at P is E(P): d_i - s_i lies in the range of M_i.
        predicted = E - (0.5 * float(np.sum(P_new * (K @ P_new))) + quadratic)
        trial = _with_poles(model, P_new)
        # Newton from where the step says the material points slid; the
        # kd-tree search (global) confirms the end.
        proj_new = project_from(trial, points, slid, threads=threads)
        E_new = energy(K, P_new, proj_new["distance"], c)
        if E_new <= E:
            held = bound & ~proj["bound"]
            rho = (E - E_new) / predicted if predicted > 0 else 1.0
            still = shape_settled(proj["distance"], proj_new["distance"], tolerance, size) or \
                E - E_new <= tolerance * E
            model, P, proj, E = trial, P_new, proj_new, E_new
            history.append(E)
            eps = max(EPS_MIN, eps * max(1.0 / 3.0, 1.0 - (2.0 * min(rho, 1.0) - 1.0) ** 3))
            nu = 2.0
            if still:
                checked = closest_points(model, points, previous=proj["params"], threads=threads)
                E_checked = energy(K, P, checked["distance"], c)
                if E - E_checked <= tolerance * E:
                    proj, converged = checked, True
                    break
                proj, E = checked, E_checked  # a nearer point elsewhere on the surface: go on from there
        elif eps >= 1.0:
            converged = True  # not even the isotropic step descends: E is at its minimum to round-off
            break
        else:
            eps, nu = min(1.0, eps * nu), nu * 2.0
    return model, proj, it, converged, history


def _step(system, proj, bound, points, eps, c, max_slide):
    """One Levenberg-Marquardt step from the projection proj: (poles (ncp, 3),
    their material points at the old parameters (n, 3), the predicted slid
    parameters (n, 2), the bound flags used, ε used, the spring part of the
    step's quadratic model at the new poles).

    Points that would slide off an edge are held across it and the step is
    solved again; so is a step whose slides leave the trust region (ε grows).
    """
    # The correspondences are fixed during the step: collocate once.
    B = collocation_matrix(proj["cp"], proj["R"], system.ndof // 3)
    s, tangents = proj["foot"], Tangents(proj)
    for _ in range(INNER_PASSES):
        alpha, beta, v = tangents.projectors(bound)
        # Q = M + ε (I - M) = qa I + qb v vᵀ;  y = s + M (d - s)
        qa, qb = alpha + eps * (1.0 - alpha), (1.0 - eps) * beta
        y = s + apply_projector(alpha, beta, v, points - s)
        P_new = system.solve(proj["cp"], proj["R"], qa, qb, v, apply_projector(qa, qb, v, y), c)
        moved_s = B @ P_new
        leaving, slid = tangents.slide(bound, moved_s, points)
        if leaving.any():
            bound = bound | leaving  # hold them where they are across that edge
            continue
        # The linear model of a slide holds for short slides only: a
        # trust region of half a knot span, through ε.
        if np.max(np.abs(slid - proj["params"]), initial=0.0) > max_slide and eps < 1.0:
            eps = min(1.0, 4.0 * eps)
            continue
        break
    r = moved_s - y
    quadratic = 0.5 * c * float(np.sum(qa * np.einsum("ix,ix->i", r, r)) +
                                np.sum(qb * np.einsum("ix,ix->i", v, r) ** 2))
    return P_new, moved_s, slid, bound, eps, quadratic


# A few points may move up to this many times the rms threshold: the creep at free edges.
LOCAL_SLACK = 10.0


def shape_settled(before, after, tolerance, size):
    """True when the data's distances to the surface changed by at most
    tolerance x (size + 10⁴ rms) in rms over the data, and no single one by
    more than LOCAL_SLACK times that: the surface, as a set of points, has
    stopped moving where the data are (1 % of the residuals' rms at the
    default 1e-6, far below the scatter of noisy data).

    The rms, not the largest change, decides: once the shape has settled the
    sheet keeps sliding along itself at its free edges (the ill-conditioned
    parametrization mode), which moves the distances of the few points there
    by a little per step for hundreds of steps while the rms changes by 10⁻⁴
    of itself; waiting for the largest change to fall below the threshold
    spent most of the steps on that creep. The bound on the largest change
    keeps a region that is still moving (a feature few points hold) going."""
    if not after.size:
        return True
    change = after - before
    rms = float(np.sqrt(np.mean(after ** 2)))
    limit = tolerance * (size + 1e4 * rms)
    return float(np.sqrt(np.mean(change ** 2))) <= limit and float(np.max(np.abs(change))) <= LOCAL_SLACK * limit


def _with_poles(model, P):
    m = model.copy()
    p = m.p.reshape(-1, 4)
    p[:, :3] = P
    m.p = p.ravel()
    return m
