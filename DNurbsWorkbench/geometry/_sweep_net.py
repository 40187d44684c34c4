# SPDX-License-Identifier: GPL-3.0-or-later
"""The net of a generalized cylinder (profile swept along a trajectory) and its
derivative with respect to the generators.

Construction (tensor product of the two nets, the profile placed in the
trajectory's moving frame at each trajectory control point):

    Q_ij = T_j + M_j (P_i - c),   w_ij = w_i W_j,

with c = T(v0) the trajectory's start, knots and degrees of P along u and of
T along v, and M_j the section frame of trajectory control point j. What is
exact, for any frames M_j (R_j(v) the trajectory's rational basis):

    S(u, v) = T(v) + F(v) (P(u) - c),   F(v) = Σ_j R_j(v) M_j :

the profile's reference point c runs exactly along the trajectory, and every
cross-section is exactly the profile mapped by the linear map F(v).

* ``frame="translate"``: M_j = I, so S = T(v) + P(u) - c exactly, the rigid
  translational sweep.
* ``frame="rotation-minimizing"``: F is the least-squares fit, by the
  trajectory's own basis, of the rotation-minimizing frame R(v) (``_frames``),
  with the end frames kept exactly at clamped ends. Where R is constant
  (a straight trajectory) F = R exactly, so a circle swept along a segment is
  exactly a cylinder; along a curved trajectory F(v) is close to, not exactly,
  a rotation (a rotation field is not a spline): ``section_distortion``
  measures the largest stretch of a section, ``rigid_deviation`` the distance
  to the rigid sweep T(v) + R(v)(P(u) - c).

Control point (i, j) of the surface is flat index i * nT + j.
"""

import numpy as np

from .. import solver
from ._basis import rational_basis
from ._frames import transport

FRAMES = ("rotation-minimizing", "translate")
STEP = 1e-6  # central-difference step for the frames, relative to the trajectory's size


def section_frames(trajectory, frame):
    """(nT, 3, 3) frames M_j of the sections at the trajectory's control points.

    "translate": the identity. "rotation-minimizing": the least-squares fit
    Σ_j R_j(v) M_j ≈ R(v) (Frobenius norm, over the frame samples of
    ``_frames.transport``) of the rotation-minimizing frame R by the
    trajectory's rational basis R_j; at a clamped end the end frame is kept
    exactly (M_0 = I, and M_last = R(v1) at the far end), so the end sections
    are rigid images of the profile."""
    n = trajectory.ncp
    if frame == "translate":
        return np.repeat(np.eye(3)[None], n, axis=0)
    grid, rotations = transport(trajectory)
    B = rational_basis(trajectory, grid)  # (g, n)
    target = rotations.reshape(len(grid), 9)
    held = {} if trajectory.periodic else {0: target[0], n - 1: target[-1]}
    free = [j for j in range(n) if j not in held]
    rhs = target.copy()
    for j, m in held.items():
        rhs -= np.outer(B[:, j], m)
    M = np.empty((n, 9))
    M[free] = np.linalg.lstsq(B[:, free], rhs, rcond=None)[0]
    for j, m in held.items():
        M[j] = m
    return M.reshape(n, 3, 3)


def _start(trajectory):
    return trajectory.domain(0)[0]


def sweep_surface(profile, trajectory, frame="rotation-minimizing"):
    """The swept ``solver.Surface`` (nP, nT) of two ``solver.Curve``."""
    M = section_frames(trajectory, frame)
    c = trajectory.evaluate(_start(trajectory))
    Q = trajectory.poles[None, :, :] + np.einsum("jab,ib->ija", M, profile.poles - c)
    W = np.outer(profile.weights, trajectory.weights)
    return solver.Surface(Q, W, profile.knots, trajectory.knots, profile.degree, trajectory.degree,
                          profile.periodic, trajectory.periodic)


def sweep_net_jacobian(profile, trajectory, frame="rotation-minimizing", weights=True):
    """D = ∂p_S/∂[p_P, p_T]: (4 nP nT, 4 nP + 4 nT).

    Exact for the positions, weights and the start point c; the frames' part
    (∂M_j/∂p_T) (P_i - c) by central differences of the frame computation.
    ``weights=False`` leaves the frames' derivatives with respect to the
    trajectory's weights out (zero), for frozen weights."""
    nP, nT = profile.ncp, trajectory.ncp
    M = section_frames(trajectory, frame)
    v0 = _start(trajectory)
    Jc = trajectory.jacobian(v0)  # (3, 4 nT): ∂c/∂p_T
    arm = profile.poles - trajectory.evaluate(v0)  # (nP, 3)
    D = np.zeros((nP, nT, 4, 4 * (nP + nT)))
    for i in range(nP):
        D[i, :, 0:3, 4 * i:4 * i + 3] = M                                    # ∂Q_ij/∂P_i
        D[i, :, 3, 4 * i + 3] = trajectory.weights                           # ∂w_ij/∂w_i
    t0 = 4 * nP
    for j in range(nT):
        D[:, j, 0:3, t0 + 4 * j:t0 + 4 * j + 3] += np.eye(3)                 # ∂Q_ij/∂T_j
        D[:, j, 3, t0 + 4 * j + 3] = profile.weights                         # ∂w_ij/∂W_j
    D[:, :, 0:3, t0:] -= np.einsum("jab,bm->jam", M, Jc)[None]               # through c
    if frame != "translate":
        D[:, :, 0:3, t0:] += _frame_terms(trajectory, frame, arm, weights)   # through M_j
    return D.reshape(4 * nP * nT, 4 * (nP + nT))


def _frame_terms(trajectory, frame, arm, weights=True):
    """(nP, nT, 3, 4 nT): (∂M_j/∂p_T[m]) arm_i by central differences."""
    p = trajectory.p
    size = float(np.linalg.norm(np.ptp(trajectory.poles, axis=0))) or 1.0
    out = np.zeros((arm.shape[0], trajectory.ncp, 3, p.size))
    probe = trajectory.copy()
    for m in range(p.size):
        if m % 4 == 3 and not weights:
            continue
        h = STEP * (p[m] if m % 4 == 3 else size)
        probe.p = _bumped(p, m, h)
        plus = section_frames(probe, frame)
        probe.p = _bumped(p, m, -h)
        minus = section_frames(probe, frame)
        dM = (plus - minus) / (2.0 * h)  # (nT, 3, 3)
        out[:, :, :, m] = np.einsum("jab,ib->ija", dM, arm)
    return out


def _bumped(p, m, h):
    q = p.copy()
    q[m] += h
    return q


def section_distortion(trajectory, frame):
    """Largest stretch of a section: max over v of ||F(v)ᵀF(v) - I||₂, F(v) = Σ R_j(v) M_j."""
    grid, _ = transport(trajectory)
    M = section_frames(trajectory, frame).reshape(trajectory.ncp, 9)
    F = (rational_basis(trajectory, grid) @ M).reshape(-1, 3, 3)
    return float(max(np.linalg.norm(f.T @ f - np.eye(3), 2) for f in F))


def rigid_deviation(profile, trajectory, frame, profile_samples=64):
    """Largest distance (mm) between the sweep and the rigid rotation-minimizing sweep
    T(v) + R(v)(P(u) - c), over the frame samples in v and ``profile_samples`` in u."""
    grid, rotations = transport(trajectory)
    M = section_frames(trajectory, frame).reshape(trajectory.ncp, 9)
    F = (rational_basis(trajectory, grid) @ M).reshape(-1, 3, 3)
    u0, u1 = profile.domain(0)
    arms = np.array([profile.evaluate(u) for u in np.linspace(u0, u1, profile_samples)])
    arms -= trajectory.evaluate(_start(trajectory))
    return float(np.max(np.linalg.norm(np.einsum("gab,kb->gka", F - rotations, arms), axis=2)))
