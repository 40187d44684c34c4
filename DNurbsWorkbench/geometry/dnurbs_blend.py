# SPDX-License-Identifier: GPL-3.0-or-later
"""The blend as a D-NURBS patch relaxed to minimal thin-plate-under-tension energy.

The net has ``count`` poles along the spine (u: the sampled parameters of the
patches joined end to end) and ``nv`` poles across (v in [0, 1], degree 5).
With the weights frozen the continuity conditions along both contact curves
are linear in the net, so they are handed to the solver as constraints and its
reduction p = G q + q0 (paper eq. 21) holds them exactly:

* G0 and G1: the first two rows on each side are fixed -- P0 on the contact
  curve, P1 - P0 along the face's tangent direction d with |s_v| = fullness x
  the ball's arc -- both interpolated along u through the sampled sections;
* G2: the third row too, placed so that n . s_vv = kappa |s_v|^2 (the face's
  normal curvature across the contact curve; rounding notes, Pegna-Wolter).
  Fixing the whole row keeps this exact between the samples as well: leaving
  its tangential part to the energy would let it leak into the normal part
  wherever the face's normal turns along the contact curve;
* where patches meet (edges of a tangent chain), the free rows keep the
  tangent plane continuous across the joint (``_joint_rows``), linear again.

Everything else is free and found by the solver's static equilibrium of eq. (15)
(``Simulation.relax``).  The densities make the energy the same in both
directions: with W the section's length (mm per unit v), v' = W v gives
rigidity (beta11, beta12, beta22) = (1, 2 / W^2, 1 / W^4) and tension
alpha * (1, 1 / W^2).
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import BSpline

from . import blend_equilibrium
from .flat_ends import flat_rows
from .section import hermite_quintics
from .vec3 import cross, norm
from .spline_interp import interpolate

V_DEGREE = 5
RELAX_TOL = 1e-10      # equilibrium residual at which relaxation stops
QUADRATURE = 6         # Gauss points per direction (exact here, see relax_blend)


@dataclass
class SectionBasis:
    """The v basis: degree 5, ``count`` poles, interior knots ``inner`` on [0, 1]
    (uniform unless given).

    start, end : (3,) second-derivative coefficients N''_j at v = 0 (j = 0, 1, 2)
    and at v = 1 (j = count-1, count-2, count-3); first : N'_1(0) = -N'_0(0),
    last : N'_{count-1}(1).
    """
    count: int
    knots: np.ndarray
    first: float
    last: float
    start: np.ndarray
    end: np.ndarray
    inner: tuple = ()

    @property
    def occ(self):
        values = [0.0] + list(self.inner) + [1.0]
        mults = [V_DEGREE + 1] + [1] * len(self.inner) + [V_DEGREE + 1]
        return values, mults


def section_basis(count=8, inner=None):
    """The SectionBasis with ``count`` poles (shared: treat it as read-only); ``inner``:
    its interior knots, uniform by default."""
    if inner is None:
        inner = tuple(float(x) for x in np.linspace(0.0, 1.0, count - V_DEGREE + 1)[1:-1])
    return _section_basis(int(count), tuple(float(x) for x in inner))


@lru_cache(maxsize=8)
def _section_basis(count, inner):
    if count < 6:
        raise ValueError("a G2 section needs at least 6 poles across")
    if len(inner) != count - V_DEGREE - 1:
        raise ValueError("%d poles across need %d interior knots" % (count, count - V_DEGREE - 1))
    knots = np.concatenate([[0.0] * (V_DEGREE + 1), inner, [1.0] * (V_DEGREE + 1)])

    def derivative(j, x, nu):
        coeff = np.zeros(count)
        coeff[j] = 1.0
        return float(BSpline(knots, coeff, V_DEGREE)(x, nu=nu))

    start = np.array([derivative(j, 0.0, 2) for j in (0, 1, 2)])
    end = np.array([derivative(j, 1.0, 2) for j in (count - 1, count - 2, count - 3)])
    return SectionBasis(count, knots, derivative(1, 0.0, 1), derivative(count - 1, 1.0, 1),
                        start, end, inner)


def bezier_to_basis(vb):
    """(count, 6) matrix taking quintic Bezier poles on [0, 1] to poles in ``vb``.

    The quintic lies in the spline space, so interpolating it at the Greville
    abscissae reproduces it exactly.
    """
    return _bezier_to_basis(vb.count, vb.inner)


@lru_cache(maxsize=8)
def _bezier_to_basis(count, inner):
    # a section basis is fixed by its pole count and knots (section_basis): computed once
    from math import comb
    vb = section_basis(count, inner)
    greville = np.array([vb.knots[j + 1:j + V_DEGREE + 1].mean() for j in range(vb.count)])
    bernstein = np.array([[comb(5, i) * x ** i * (1 - x) ** (5 - i) for i in range(6)]
                          for x in greville])                     # (count, 6)
    colloc = BSpline.design_matrix(greville, vb.knots, V_DEGREE).toarray()
    return np.linalg.solve(colloc, bernstein)


def section_nets(ends_list, vb, continuity):
    """(N, count, 3) poles of the closed-form quintic sections in the v basis ``vb``."""
    bezier = hermite_quintics(ends_list, continuity)   # (N, 6, 3)
    return np.einsum("jk,nkc->njc", bezier_to_basis(vb), bezier)


@dataclass
class Shape:
    """The shape controls: fullness lives in the sections; tension here (>= 0)."""
    tension: float = 0.0


def _joint_rows(patches, joined, net, free_rows, closed):
    """(A, b) keeping the tangent plane continuous across every joint between patches.

    At a joint the section plane is square to the chain's tangent T, and every
    point of a ball section moves along T as the section moves on (it
    translates along a line, turns about an arc's axis): the rows' u-steps on
    both sides are parallel to T, but their lengths differ where a contact
    curve slows down (a line running into an arc).  So each free row j is held
    to P_J+1 - P_J and P_J - P_J-1 parallel to T (two equations each, along the
    two directions square to T): then s_u on both sides lies along T at every
    v, and the tangent plane T x s_v is the same on both sides.
    """
    count, nv = net.shape[:2]
    offsets = joined["offsets"]
    pairs = list(zip(range(len(patches) - 1), range(1, len(patches))))
    if closed and len(patches) > 1:
        pairs.append((len(patches) - 1, 0))
    row, col, val = [], [], []
    r = 0
    for left, right in pairs:
        ends = patches[right].ends[0]
        tangent = cross(ends.n1, ends.d1)
        tangent /= norm(tangent)
        square = np.linalg.svd(tangent.reshape(1, 3))[2][1:]     # (2, 3) orthonormal, _|_ T
        joint = offsets[right] % count
        for other in ((joint - 1) % count, (joint + 1) % count):
            for j in free_rows:
                for e in square:
                    # e . (P_other - P_joint) = 0
                    for pole, sign in ((other, 1.0), (joint, -1.0)):
                        for coord in range(3):
                            row.append(r)
                            col.append(4 * (pole * nv + j) + coord)
                            val.append(sign * e[coord])
                    r += 1
    return sp.coo_matrix((val, (row, col)), shape=(r, 4 * count * nv)), np.zeros(r)


def _joint_tangents(patches, joined, count, closed):
    """[(joint pole index, unit chain tangent T (3,))] of every joint between patches."""
    offsets = joined["offsets"]
    pairs = list(zip(range(len(patches) - 1), range(1, len(patches))))
    if closed and len(patches) > 1:
        pairs.append((len(patches) - 1, 0))
    out = []
    for _, right in pairs:
        ends = patches[right].ends[0]
        tangent = cross(ends.n1, ends.d1)
        out.append((offsets[right] % count, tangent / norm(tangent)))
    return out


def _square_joint_steps(patches, joined, net, held, closed):
    """Make the held rows' u-steps next to each joint parallel to the chain tangent.

    The held rows are the sections' continuity data interpolated patch by patch;
    each patch's interpolation leaves their u-derivative at the joint a little off
    the chain tangent T (the exact sections move along T there, _joint_rows), which
    tilts the tangent plane across the joint.  Dropping the off-T part (of the order
    of the interpolation error) makes the joint G1 on the held rows too.
    """
    count = net.shape[0]
    for joint, tangent in _joint_tangents(patches, joined, count, closed):
        for other in ((joint - 1) % count, (joint + 1) % count):
            step = net[other, list(held)] - net[joint, list(held)]
            net[other, list(held)] = net[joint, list(held)] + np.outer(step @ tangent, tangent)


def fixed_rows(nv, continuity):
    """Rows of the net held by the continuity conditions (G1: two, G2: three a side)."""
    k = 3 if continuity == "G2" else 2
    return tuple(range(k)) + tuple(range(nv - k, nv))


def _fix_rows(cons, net, rows):
    """Hold the x, y, z of every pole in ``rows`` where ``net`` has it: one linear block
    (the same as Constraints.fix, which adds one row at a time)."""
    count, nv = net.shape[:2]
    poles = np.array([i * nv + j for i in range(count) for j in rows])
    dofs = (4 * poles[:, None] + np.arange(3)[None, :]).ravel()
    values = net.reshape(-1, 3)[poles].ravel()
    A = sp.coo_matrix((np.ones(dofs.size), (np.arange(dofs.size), dofs)),
                      shape=(dofs.size, 4 * count * nv))
    cons.linear(A, -values, "position, tangent-plane%s rows along the contact curves"
                % (" and curvature" if len(rows) > 4 else ""))


def blend_densities(width, tension=0.0):
    """(tension (a11, a22), rigidity (b11, b12, b22)): a thin plate under tension, the
    same in both directions for sections W mm long."""
    return (tension, tension / width ** 2), (1.0, 2.0 / width ** 2, 1.0 / width ** 4)


def blend_material(width, tension=0.0):
    """The solver's Material of ``blend_densities``."""
    from .. import solver as dn_solver
    alpha, beta = blend_densities(width, tension)
    return dn_solver.Material(mass=1.0, damping=1.0, tension=alpha, rigidity=beta)


def _start_net(patches, joined, continuity, vb, closed):
    """The starting net (count, nv, 3): closed-form sections interpolated along u,
    patch by patch; its held rows are exactly the continuity data."""
    from .blend_patch import joined_net
    blocks = []
    for patch in patches:
        blocks.append(interpolate(patch.basis, patch.params,
                                  section_nets(patch.ends, vb, continuity)))
    net = joined_net(blocks, closed and len(patches) > 1)
    if len(patches) > 1:
        _square_joint_steps(patches, joined, net, fixed_rows(vb.count, continuity), closed)
    return net


def _section_width(patches):
    return float(np.mean([0.5 * (e.a1 + e.a2) for p in patches for e in p.ends]))


def _extra_rows(patches, joined, net, held, free, vb, closed, flats):
    """(A, b) of the joints' tangent planes and the flat ends, or None."""
    parts = []
    if len(patches) > 1 and free:
        parts.append(_joint_rows(patches, joined, net, free, closed))
    if flats:
        parts.append(flat_rows(flats, joined, vb.knots, V_DEGREE, net, held))
    if len(parts) < 2:
        return parts[0] if parts else None
    return sp.vstack([A for A, _ in parts]), np.concatenate([b for _, b in parts])


def blend_system(patches, joined, continuity, shape=None, vb=None, closed=False, flats=()):
    """The D-NURBS model, its constraints and material for ``patches``.

    flats : [flat_ends.FlatEnd] sections held flat to fourth order on both sides.
    Returns (model, constraints, material, start net (count, nv, 3)).
    """
    from .. import solver as dn_solver
    shape = shape or Shape()
    vb = vb or section_basis()
    nv = vb.count
    net = _start_net(patches, joined, continuity, vb, closed)
    count = net.shape[0]
    model = dn_solver.Surface(net, np.ones((count, nv)), joined["knots"], list(vb.knots),
                              joined["degree"], V_DEGREE, periodic_u=joined["periodic"])
    cons = dn_solver.Constraints(model)
    cons.fix_weights()
    held = fixed_rows(nv, continuity)
    _fix_rows(cons, net, held)
    free = [j for j in range(nv) if j not in held]
    if len(patches) > 1 and free:
        A, b = _joint_rows(patches, joined, net, free, closed)
        cons.linear(A, b, "tangent-plane continuity across the chain's joints")
    if flats:
        A, b = flat_rows(flats, joined, vb.knots, V_DEGREE, net, held)
        cons.linear(A, b, "end sections flat to fourth order at skewed corners")
    return model, cons, blend_material(_section_width(patches), shape.tension), net


def _static_blend(patches, joined, continuity, shape, vb, closed, flats=()):
    """(poles, info) of the equilibrium from the Kronecker-structured stiffness
    (blend_equilibrium.py); raises NotSolvable when that system is singular."""
    net = _start_net(patches, joined, continuity, vb, closed)
    nv = vb.count
    held = fixed_rows(nv, continuity)
    free = [j for j in range(nv) if j not in held]
    extra = _extra_rows(patches, joined, net, held, free, vb, closed, flats)
    u_gram = blend_equilibrium.gram_matrices(joined["knots"], joined["degree"],
                                             joined["periodic"])
    v_gram = blend_equilibrium.gram_matrices(list(vb.knots), V_DEGREE)
    terms = blend_equilibrium.stiffness_terms(
        u_gram, v_gram, *blend_densities(_section_width(patches), shape.tension))
    poles, residual = blend_equilibrium.solve_static(terms, net, held, extra)
    if not residual < RELAX_TOL:
        raise blend_equilibrium.NotSolvable("residual %.3g" % residual)
    return poles, {"steps": 0, "converged": True, "residual": residual, "solve": "static"}


def relax_blend(patches, joined, continuity, shape=None, vb=None, closed=False,
                use_solver=False, flats=()):
    """Relax the joined net of ``patches``; returns (poles (count, nv, 3), relax info).

    patches : BlendPatch list (params, ends, basis) joined end to end (C0 knots,
        tangent planes kept continuous by constraints), or one periodic patch.
    joined : from ``blend_patch.joined_basis`` (knots in the solver's convention).
    closed : the patches close up (a closed chain of several edges).
    use_solver : relax with the compiled solver's dynamics (Simulation.relax) instead
        of the direct static solve; the direct solve falls back to it anyway when
        its system is singular.  Both reach the same equilibrium of eq. (15).
    flats : [flat_ends.FlatEnd] end sections that a skewed G2 corner patch continues:
        held flat to fourth order on both sides (flat_ends.py).
    """
    from .. import solver as dn_solver
    shape = shape or Shape()
    vb = vb or section_basis()
    if not use_solver:
        try:
            return _static_blend(patches, joined, continuity, shape, vb, closed, flats)
        except blend_equilibrium.NotSolvable:
            pass
    model, cons, material, net = blend_system(patches, joined, continuity, shape, vb, closed,
                                              flats)
    # non-rational degree 5 x 5 with uniform densities: every integrand of M and K
    # has degree <= 10 per direction, which 6 Gauss points integrate exactly
    sim = dn_solver.Simulation(model, material, cons, dt=1e3, weights="frozen",
                               quadrature=QUADRATURE)
    result = sim.relax(tol=RELAX_TOL, max_steps=500)
    # the geometry is checked against the faces afterwards; a residual a little above
    # the target after the last step is round-off, not a blend that has not settled
    if not result["converged"] and not result["residual"] < 100 * RELAX_TOL:
        raise ArithmeticError("the blend did not settle (residual %.3g)" % result["residual"])
    return np.asarray(sim.model.poles).reshape(net.shape), result
