# SPDX-License-Identifier: GPL-3.0-or-later
"""The constrained D-NURBS generalized cylinder of a morph (paper section 7.6).

Frame coordinates (``_morph_plane.Frame``): x, y in the shapes' plane, z the blend axis.
The surface has u along the blend (time) and v around the shapes (periodic); control
point (i, j) is poles[i, j], flat index i * nv + j (solver.py). Its weights are
w[i, j] = wu[i] * wv[j], wv the shapes' common weights: then every u = t iso-curve has
poles at one height, i.e. every section is planar. Constraints (p = G q + q0, eq. 21):

* every control point keeps its z (the paper's "u coordinates of the control points are
  fixed"): row i at the height of its place along the blend;
* shape k is the iso-curve at u = t_k: sum_i N_i(t_k) P[i, j] = shape_k pole j (x, y);
  for t = 0 and 1 these are the end rows (clamped u knots);
* ``preserve_rotation``: see ``helical_net``.

Everything else is free under the internal energy of eq. (15); with frozen weights and
linear constraints ``Simulation.relax`` is one direct sparse solve (the exact minimum).
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._morph_errors import MorphError

MAX_HELIX_ANGLE = 170.0  # degrees one helical segment may turn (cos(theta / 2) > 0.087)


@dataclass
class Blend:
    """The shapes in frame coordinates on one v basis, and where they sit along u.

    poles (K, nv, 3) with z = heights[k]; wv (nv,); knots_v (nv + 1,) periodic; degree_v;
    times (K,) increasing from 0 to 1; heights (K,); centroids (K, 2); angles (K - 1,)
    radians turned from shape k to k + 1 (used with preserve_rotation)."""

    poles: np.ndarray
    wv: np.ndarray
    knots_v: np.ndarray
    degree_v: int
    times: np.ndarray
    heights: np.ndarray
    centroids: np.ndarray
    angles: np.ndarray


def clamped_knots(nu, degree=2):
    inner = np.arange(1, nu - degree) / (nu - degree)
    return np.concatenate([[0.0] * (degree + 1), inner, [1.0] * (degree + 1)])


def u_basis(solver, knots_u, degree_u, t):
    """(nu,) values of the (polynomial) u B-splines at t."""
    nu = len(knots_u) - degree_u - 1
    curve = solver.Curve(np.zeros((nu, 3)), np.ones(nu), knots_u, degree_u)
    return curve.jacobian(float(t))[0, 0::4]


def energy_net(solver, blend, rows):
    """(poles (nu, nv, 3), weights (nu, nv), knots_u, degree_u, constraint rows (A, b)) of
    the free blend:
    ``rows`` control rows at the Greville places of uniform clamped quadratic u knots."""
    K, nv = blend.poles.shape[:2]
    if rows < max(3, K + 1 if K > 2 else 3):
        raise MorphError(f"rows must be at least {max(3, K + 1 if K > 2 else 3)} for {K} "
                         f"shapes, got {rows}")
    knots_u = clamped_knots(rows)
    greville = 0.5 * (knots_u[1:rows + 1] + knots_u[2:rows + 2])
    # Start with the inner rows on the axis, far from the equilibrium: the solver measures
    # its residual relative to the first one, which is zero at a start already in equilibrium.
    poles = np.zeros((rows, nv, 3))
    poles[0], poles[-1] = blend.poles[0], blend.poles[-1]
    # z is affine in t (checked by the caller), so rows at Greville heights keep it so
    # (linear precision): section t lies at height z(t).
    z0, z1 = blend.heights[0], blend.heights[-1]
    poles[:, :, 2] = (z0 + greville * (z1 - z0))[:, None]
    weights = np.tile(blend.wv, (rows, 1))
    A, b = [], []
    for k, t in enumerate(blend.times):
        N = u_basis(solver, knots_u, 2, t)
        a, c = _iso_rows(N, nv, blend.poles[k])
        A.append(a)
        b.append(c)
    return poles, weights, knots_u, 2, (sp.vstack(A), np.concatenate(b))


def _iso_rows(N, nv, target):
    """Rows of sum_i N_i P[i, j, c] - target[j, c] = 0 for c in x, y (over the flat p)."""
    nu = len(N)
    rows, cols, vals, b = [], [], [], []
    r = 0
    for j in range(nv):
        for c in range(2):
            for i in np.nonzero(np.abs(N) > 0)[0]:
                rows.append(r)
                cols.append(4 * (i * nv + j) + c)
                vals.append(N[i])
            b.append(-target[j, c])
            r += 1
    return sp.coo_matrix((vals, (rows, cols)), shape=(r, 4 * nu * nv)), np.array(b)


ROTATION_CONSTRAINTS = ("arc", "radial")


def helical_net(blend, constraint="arc"):
    """(poles, weights, knots_u, degree_u, constraint rows) of the rotation-preserving blend.

    One rational cubic segment per pair of consecutive shapes (u knots of multiplicity 3
    at the inner shapes, so row 3k is shape k). Shapes a, b with centroids c_a, c_b and
    the angle theta between them; with tau in [0, 1] along the segment the section is

        S(tau) = (1 - tau) c_a + tau c_b + R(phi(tau)) ((1 - tau) A_j + tau B_j),
        A_j = a_j - c_a,  B_j = R(-theta) (b_j - c_b),

    the linear blend of a and b turned back by theta, rotated by the circular-arc angle
    phi in [0, theta] and carried along the line of the centroids. R(phi) is the rational
    quadratic arc with matrix poles I, R(theta / 2) / h, R(theta), weights 1, h, 1
    (h = cos(theta / 2)); multiplied by the linear factors it is a rational cubic whose
    control rows ``_helix_rows`` computes. Rotated copies therefore turn rigidly (the
    section keeps its area) instead of shrinking. ``constraint="arc"`` holds the two inner
    rows of every segment there; ``"radial"`` holds only the component of each of their
    control points along its direction from the segment's axis (its distance from the
    axis, to first order) and leaves the placement along the arc to the internal energy
    (eq. 15).
    """
    if constraint not in ROTATION_CONSTRAINTS:
        raise MorphError(f"rotation_constraint must be one of {ROTATION_CONSTRAINTS}, "
                         f"got {constraint!r}")
    K, nv = blend.poles.shape[:2]
    for k, theta in enumerate(blend.angles):
        if abs(np.degrees(theta)) > MAX_HELIX_ANGLE:
            raise MorphError(f"the rotation of {np.degrees(theta):.4g} degrees from shape {k + 1} "
                             f"to shape {k + 2} is too large for one helical segment (at most "
                             f"{MAX_HELIX_ANGLE:g}); add an intermediate shape")
    nu = 3 * (K - 1) + 1
    knots_u = np.concatenate([[0.0] * 4, np.repeat(blend.times[1:-1], 3), [1.0] * 4])
    wu = np.ones(nu)
    poles = np.empty((nu, nv, 3))
    poles[0::3] = blend.poles
    rows = [_hold_rows(poles, i, "xy") for i in range(0, nu, 3)]
    for k, theta in enumerate(blend.angles):
        inner, weights, centre = _helix_rows(blend, k, theta)
        for r in (1, 2):
            i = 3 * k + r
            poles[i] = inner[r - 1]
            wu[i] = weights[r - 1]
            if constraint == "arc":
                rows.append(_hold_rows(poles, i, "xy"))
            else:
                rows.append(_radial_rows(poles, i, centre[r - 1]))
                poles[i, :, :2] = centre[r - 1]  # start away from the equilibrium (energy_net)
    weights = wu[:, None] * blend.wv[None, :]
    A = sp.vstack([r[0] for r in rows])
    b = np.concatenate([r[1] for r in rows])
    return poles, weights, knots_u, 3, (A, b)


def _helix_rows(blend, k, theta):
    """The two inner rows (2, nv, 3), their u weights (2,) and the points (2, 2) of the
    axis they refer to, for segment k.

    Bernstein products (quadratic coefficients q0..q2 times linear l0, l1 = cubic
    (q0 l0, (2 q1 l0 + q0 l1) / 3, (q2 l0 + 2 q1 l1) / 3, q2 l1)) of the arc's
    homogeneous matrix poles (I, h R(theta / 2) / h, R(theta)) with the linear blend, and
    of its weights (1, h, 1) with the centroids and heights."""
    h = np.cos(0.5 * theta)
    ca, cb = blend.centroids[k], blend.centroids[k + 1]
    za, zb = blend.heights[k], blend.heights[k + 1]
    A = blend.poles[k, :, :2] - ca
    B = (blend.poles[k + 1, :, :2] - cb) @ _rotation(-theta).T
    half, full = _rotation(0.5 * theta), _rotation(theta)
    d = np.array([(2 * h + 1) / 3, (2 * h + 1) / 3])
    homogeneous_xy = [(2 * (A @ half.T) + B) / 3, (A @ full.T + 2 * (B @ half.T)) / 3]
    homogeneous_c = [(2 * h * ca + cb) / 3, (ca + 2 * h * cb) / 3]
    homogeneous_z = [(2 * h * za + zb) / 3, (za + 2 * h * zb) / 3]
    nv = A.shape[0]
    rows = np.empty((2, nv, 3))
    centre = np.empty((2, 2))
    for r in range(2):
        centre[r] = homogeneous_c[r] / d[r]
        rows[r, :, :2] = (homogeneous_c[r] + homogeneous_xy[r]) / d[r]
        rows[r, :, 2] = homogeneous_z[r] / d[r]
    return rows, d, centre


def _radial_rows(poles, i, centre):
    """d_j . (P[i, j] - centre) = |P[i, j] - centre| with d_j the unit direction from the
    centre to the current P[i, j]: the radial component is held, the tangential is free."""
    nu, nv = poles.shape[:2]
    rows, cols, vals, b = [], [], [], []
    for j in range(nv):
        d = poles[i, j, :2] - centre
        r = np.linalg.norm(d)
        if r == 0.0:
            continue  # on the axis: no direction to hold
        for c in range(2):
            rows.append(len(b))
            cols.append(4 * (i * nv + j) + c)
            vals.append(d[c] / r)
        b.append(-(d @ centre / r + r))
    return sp.coo_matrix((vals, (rows, cols)), shape=(len(b), 4 * nu * nv)), np.array(b)


def _rotation(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _hold_rows(poles, i, coords):
    nu, nv = poles.shape[:2]
    rows, cols, b = [], [], []
    for j in range(nv):
        for c in ("xyz".index(ch) for ch in coords):
            rows.append(len(rows))
            cols.append(4 * (i * nv + j) + c)
            b.append(-poles[i, j, c])
    A = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(rows), 4 * nu * nv))
    return A, np.array(b)


def solve(solver, blend, poles, weights, knots_u, degree_u, linear, material, tolerance=1e-12):
    """Relax the net to its energy minimum; (solver.Surface, relax report)."""
    nu, nv = poles.shape[:2]
    surface = solver.Surface(poles, weights, knots_u, blend.knots_v, degree_u, blend.degree_v,
                             False, True)
    constraints = solver.Constraints(surface)
    heights = [_hold_rows(poles, i, "z") for i in range(nu)]
    A = sp.vstack([linear[0]] + [h[0] for h in heights])
    b = np.concatenate([linear[1]] + [h[1] for h in heights])
    constraints.linear(A, b, label="morph: shapes on their iso-curves, heights held")
    constraints.fix_weights()
    simulation = solver.Simulation(surface, material, constraints, weights="frozen")
    report = simulation.relax(tol=tolerance, max_steps=1000)
    return simulation.model, report
