# SPDX-License-Identifier: GPL-3.0-or-later
"""The exact net of Piegl's swung surface and its derivative with respect to the generators.

S(u, v) = (α P_x(u) T_x(v), α P_x(u) T_y(v), P_z(u)) for a profile P in the XZ
plane and a trajectory T in the XY plane. With P = Σ R_i(u) P_i and
T = Σ R_j(v) T_j (rational bases, weights w_i and W_j), the NURBS with

    Q_ij = (α x_i X_j, α x_i Y_j, z_i),   w_ij = w_i W_j,

knots and degrees of P along u and of T along v is S exactly: Σ N_i N_j w_i W_j
Q_ij / (Σ N_i w_i)(Σ N_j W_j) factors into the products above, and the z row
sums to P_z(u) because the Q_ij z do not depend on j. Control point (i, j) of
the surface is flat index i * nT + j (row-major, u = profile index first).
"""

import numpy as np

from .. import solver


def swing_surface(profile, trajectory, alpha=1.0):
    """The swung ``solver.Surface`` (nP, nT) of two ``solver.Curve``."""
    P, w = profile.poles, profile.weights
    T, W = trajectory.poles, trajectory.weights
    Q = np.empty((len(P), len(T), 3))
    Q[:, :, 0] = alpha * np.outer(P[:, 0], T[:, 0])
    Q[:, :, 1] = alpha * np.outer(P[:, 0], T[:, 1])
    Q[:, :, 2] = P[:, 2][:, None]
    return solver.Surface(Q, np.outer(w, W), profile.knots, trajectory.knots, profile.degree,
                          trajectory.degree, profile.periodic, trajectory.periodic)


def swing_net_jacobian(profile, trajectory, alpha=1.0):
    """D = ∂p_S/∂[p_P, p_T]: (4 nP nT, 4 nP + 4 nT), exact (the net is bilinear).

    Rows: surface coordinates [x, y, z, w] of control point i * nT + j; columns:
    the profile's p then the trajectory's p."""
    nP, nT = profile.ncp, trajectory.ncp
    pP = profile.p.reshape(nP, 4)
    pT = trajectory.p.reshape(nT, 4)
    D = np.zeros((nP, nT, 4, 4 * (nP + nT)))
    i = np.repeat(np.arange(nP), nT)
    j = np.tile(np.arange(nT), nP)
    pi, tj = 4 * i, 4 * nP + 4 * j  # first column of profile point i, trajectory point j
    D[i, j, 0, pi + 0] = alpha * pT[j, 0]   # ∂(α x_i X_j)/∂x_i
    D[i, j, 0, tj + 0] = alpha * pP[i, 0]   # ∂(α x_i X_j)/∂X_j
    D[i, j, 1, pi + 0] = alpha * pT[j, 1]
    D[i, j, 1, tj + 1] = alpha * pP[i, 0]
    D[i, j, 2, pi + 2] = 1.0                # ∂z_i/∂z_i
    D[i, j, 3, pi + 3] = pT[j, 3]           # ∂(w_i W_j)/∂w_i
    D[i, j, 3, tj + 3] = pP[i, 3]
    return D.reshape(4 * nP * nT, 4 * (nP + nT))
