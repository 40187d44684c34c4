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

from ._fit_spatial import closest_points, collocation_matrix, project_from

# ε never falls below EPS_MIN: a proximal term that keeps each slide modest
# (pure Gauss-Newton slides far along an ill-conditioned valley near free edges).
EPS_START, EPS_MIN = 1e-2, 1e-2
INNER_PASSES = 8


def normal_projectors(proj, bound):
    """M_i (n, 3, 3): the springs' directions after eliminating the free
    parameters; bound (n,) flags the fixed ones (1: u, 2: v, 3: both)."""
    su, sv = proj["du"], proj["dv"]
    n = su.shape[0]
    M = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    normal = np.cross(su, sv)
    length = np.linalg.norm(normal, axis=1)
    inside = (bound == 0) & (length > 0)
    nn = normal[inside] / length[inside, None]
    M[inside] = nn[:, :, None] * nn[:, None, :]
    # On an edge only the tangent of the free parameter is eliminated.
    for flag, tangent in ((1, sv), (2, su)):
        sel = bound == flag
        t = tangent[sel]
        tl = np.linalg.norm(t, axis=1)
        ok = tl > 0
        idx = np.flatnonzero(sel)[ok]
        t = t[ok] / tl[ok, None]
        M[idx] = np.eye(3) - t[:, :, None] * t[:, None, :]
    return M


def predicted_slide(proj, bound, moved, points):
    """Where the linearized step slides the material points: (flags (n,) of
    the free parameters it would push outside [0, 1] (1: u, 2: v), the slid
    parameters u_i + δu_i (n, 2) clipped to the domain).

    Eliminating δu_i assumes the material point may slide anywhere; near an
    edge of the sheet it may not, so such a parameter is held for the step
    (an active set, like the bounds of the Newton projection).
    moved: s at the old parameters with the step's poles (n, 3).
    """
    r = moved - points
    su, sv, uv = proj["du"], proj["dv"], proj["params"]
    g = np.column_stack([np.einsum("ix,ix->i", su, r), np.einsum("ix,ix->i", sv, r)])
    G = np.stack([np.einsum("ix,ix->i", su, su), np.einsum("ix,ix->i", su, sv),
                  np.einsum("ix,ix->i", sv, sv)], axis=1)
    delta = np.zeros_like(g)
    det = G[:, 0] * G[:, 2] - G[:, 1] ** 2
    ok = (bound == 0) & (det > 0)
    delta[ok, 0] = -(G[ok, 2] * g[ok, 0] - G[ok, 1] * g[ok, 1]) / det[ok]
    delta[ok, 1] = -(G[ok, 0] * g[ok, 1] - G[ok, 1] * g[ok, 0]) / det[ok]
    only_v = (bound == 1) & (G[:, 2] > 0)
    delta[only_v, 1] = -g[only_v, 1] / G[only_v, 2]
    only_u = (bound == 2) & (G[:, 0] > 0)
    delta[only_u, 0] = -g[only_u, 0] / G[only_u, 0]
    new = uv + delta
    out = np.zeros(len(uv), dtype=int)
    for d, flag in ((0, 1), (1, 2)):
        leaving = ((bound & flag) == 0) & ((new[:, d] < 0.0) | (new[:, d] > 1.0))
        out |= np.where(leaving, flag, 0)
    return out, np.clip(new, 0.0, 1.0)


class NormalSystem:
    """The step's normal equations, assembled per knot-span cell.

    Minimizes ½ Σ_x P_xᵀ K P_x + ½ c Σ (B_i P - y_i)ᵀ Q_i (B_i P - y_i) with
    Q_i = M_i + ε (I - M_i) and y_i = s_i + M_i (d_i - s_i): springs of
    stiffness c across, ε c along the surface. Unknowns: dof 3 a + x.
    """

    _PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))

    def __init__(self, K):
        import scipy.sparse as sp
        self.K3 = sp.kron(sp.csr_matrix(K), sp.identity(3), format="csr")
        self.ndof = self.K3.shape[0]

    def solve(self, cp, R, Q, y, c):
        """Poles (ncp, 3) minimizing the step's quadratic model."""
        blocks, rhs, dofs = self._cell_blocks(cp, R, Q, y)
        n = self.ndof
        flat = (dofs[:, :, None] * n + dofs[:, None, :]).ravel()
        b = np.bincount(dofs.ravel(), weights=rhs.ravel(), minlength=n)
        import scipy.sparse as sp
        import scipy.sparse.linalg as sla
        H = sp.csc_matrix((c * blocks.ravel(), (flat // n, flat % n)), shape=(n, n)) + self.K3
        return sla.splu(H.tocsc()).solve(c * b).reshape(-1, 3)

    def _cell_blocks(self, cp, R, Q, y):
        """Per knot-span cell: Σ_i (R_i R_iᵀ) ⊗ Q_i (ncell, 3 nloc, 3 nloc),
        Σ_i R_i ⊗ Q_i y_i (ncell, 3 nloc), and the cells' dofs (ncell, 3 nloc).

        Points are padded per cell to one length so that each sum is one
        batched matrix product."""
        nloc = cp.shape[1]
        cell, first, counts = _cells(cp)
        order = np.argsort(first, kind="stable")
        starts = np.r_[0, np.cumsum(counts)[:-1]]
        slot = np.empty(len(order), dtype=np.int64)
        slot[order] = np.arange(len(order)) - np.repeat(starts, counts)
        ncell, width = len(counts), int(counts.max())
        Rp = np.zeros((ncell, width, nloc))
        Rp[first, slot] = R
        Qp = np.zeros((ncell, width, 3, 3))
        Qp[first, slot] = Q
        Qy = np.zeros((ncell, width, 3))
        Qy[first, slot] = np.einsum("ixy,iy->ix", Q, y)
        blocks = np.empty((ncell, nloc, 3, nloc, 3))
        Rt = Rp.transpose(0, 2, 1)
        for x, z in self._PAIRS:
            G = Rt @ (Rp * Qp[:, :, x, z, None])
            blocks[:, :, x, :, z] = G
            blocks[:, :, z, :, x] = G
        rhs = Rt @ Qy  # (ncell, nloc, 3)
        dofs = (3 * cell[:, :, None] + np.arange(3)).reshape(ncell, 3 * nloc)
        return blocks.reshape(ncell, 3 * nloc, 3 * nloc), rhs.reshape(ncell, 3 * nloc), dofs


def _cells(cp):
    """(control points of each cell (ncell, nloc), cell of each point (n,), points per cell)."""
    keys, first, counts = np.unique(cp[:, 0], return_inverse=True, return_counts=True)
    rows = np.zeros(len(keys), dtype=np.int64)
    rows[first] = np.arange(len(first))  # any point of the cell names its control points
    return cp[rows], first, counts


def apply_rows(cp, R, P):
    """B P: (n, 3) material points of collocation rows (cp, R) for poles P (ncp, 3)."""
    return collocation_matrix(cp, R, P.shape[0]) @ P


def energy(K, P, distances, c):
    """E = ½ Σ_x P_xᵀ K P_x + ½ c Σ dist²."""
    return 0.5 * float(np.sum(P * (K @ P))) + 0.5 * c * float(np.sum(distances ** 2))


def gauss_newton(model, params, points, K, c, max_iterations, tolerance, size, threads=1):
    """Levenberg-Marquardt / Gauss-Newton on E from (model, params).

    Above its floor, ε follows the gain ratio ρ = (actual decrease) /
    (decrease of the step's quadratic model), as in Nielsen's rule (Madsen,
    Nielsen and Tingleff, "Methods for non-linear least squares problems",
    2004), and grows while a slide would exceed half a knot span.
    Stops when the data's distances to the surface settle (`shape_settled`)
    or E falls by less than tolerance x E. Returns (model, projection dict, iterations, converged,
    energy history).
    """
    system = NormalSystem(K)
    model = model.copy()
    P = model.poles.reshape(-1, 3)
    proj = closest_points(model, points, previous=params, threads=threads)
    E = energy(K, P, proj["distance"], c)
    history = [E]
    eps, nu, converged, it = EPS_START, 2.0, False, 0
    max_slide = 0.5 * min(1.0 / len(model.spans(0)), 1.0 / len(model.spans(1)))
    held = np.zeros(len(points), dtype=proj["bound"].dtype)
    for it in range(1, max_iterations + 1):
        # Points held at an edge in the last step most likely need it again.
        cp, R, bound = proj["cp"], proj["R"], proj["bound"] | held
        for _ in range(INNER_PASSES):
            M = normal_projectors(proj, bound)
            Q = M + eps * (np.eye(3) - M)
            s = proj["foot"]
            y = s + np.einsum("ixy,iy->ix", M, points - s)
            P_new = system.solve(cp, R, Q, y, c)
            moved_s = apply_rows(cp, R, P_new)
            leaving, slid = predicted_slide(proj, bound, moved_s, points)
            if leaving.any():
                bound = bound | leaving  # hold them where they are across that edge
                continue
            # The linear model of a slide holds for short slides only: a
            # trust region of half a knot span, through ε.
            if np.max(np.abs(slid - proj["params"]), initial=0.0) > max_slide and eps < 1.0:
                eps = min(1.0, 4.0 * eps)
                continue
            break
        # The quadratic model at P is E(P): d_i - s_i lies in the range of M_i.
        r = moved_s - y
        predicted = E - (0.5 * float(np.sum(P_new * (K @ P_new)))
                         + 0.5 * c * float(np.einsum("ix,ixy,iy->", r, Q, r)))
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


def shape_settled(before, after, tolerance, size):
    """True when no data point's distance to the surface changed by more than
    tolerance x (size + 10⁴ rms): the surface, as a set of points, has
    stopped moving (it may still slide along itself, which changes its
    parametrization but not its shape), or moves by amounts far below the
    scatter of the data (1 % of the residuals' rms at the default 1e-6)."""
    rms = float(np.sqrt(np.mean(after ** 2))) if after.size else 0.0
    return float(np.max(np.abs(after - before), initial=0.0)) <= tolerance * (size + 1e4 * rms)


def _with_poles(model, P):
    m = model.copy()
    p = m.p.reshape(-1, 4)
    p[:, :3] = P
    m.p = p.ravel()
    return m
