# SPDX-License-Identifier: GPL-3.0-or-later
"""Static equilibrium of two D-NURBS generators under springs on them and on the
surface they generate (sweep or swing), with frozen weights.

The two curves form one multi-patch system, p = [p_P, p_T], held by their
constraints, p = G q + q0 (eq. 21, ``Constraints.reduce``). The energy is

    E(p) = ½ (p - p̂)ᵀ K (p - p̂)                          internal, eq. (15)
         + Σ_gen   k/2 |c(u) - d|²                      springs on a generator, eq. (19)
         + Σ_surf  k/2 |S(u, v; p_S(p)) - d|²           springs on the surface

with K the block-diagonal stiffness of the two curves (solver.matrices) and
p̂ the drawn generators (``rest="drawn"``: the drawn shape carries no stress,
so without forces nothing moves) or 0 (``rest="none"``: eq. (15) as in the
paper, where tension shrinks a free curve). A surface spring's force on the
generators is the chain rule: ∂S/∂p = J_S(u, v) D with J_S the surface's
Jacobian at the material point (eqs. 4-9) and D = ∂p_S/∂p the derivative of
the surface net with respect to the generators (the builder's
``net_jacobian``). E is minimized over q by Gauss-Newton (Hessian Gᵀ(K + Σ k
AᵀA)G, A the spring Jacobians) with a backtracking line search on E; steps
are least-squares solutions, so directions that no force and no constraint
fixes (e.g. a free generator's translation) do not move.
"""

import numpy as np
import scipy.linalg

from .. import solver
from ._cross_section_errors import CrossSectionError


class GeneratorSystem:
    """Profile and trajectory as one frozen-weight multi-patch system."""

    def __init__(self, builder, profile, trajectory, rest="drawn"):
        if rest not in ("drawn", "none"):
            raise CrossSectionError("rest: must be 'drawn' or 'none', got %r" % (rest,))
        self.builder = builder
        self.generators = (profile, trajectory)
        self.models = [profile.curve.copy(), trajectory.curve.copy()]
        self.offsets = np.cumsum([0] + [4 * m.ncp for m in self.models])
        constraints = solver.Constraints(self.models)
        constraints.fix_weights()
        for k, g in enumerate(self.generators):
            g.add_constraints(constraints, k)
        builder.add_constraints(constraints, self.models)  # e.g. a swing's planes
        G, q0 = constraints.reduce(weights="frozen")
        _check_consistent(constraints)
        self.G = G.toarray()
        self.q0 = np.asarray(q0)
        blocks = [solver.matrices(m, g.material, weights="frozen")[2].toarray()
                  for m, g in zip(self.models, self.generators)]
        self.K = scipy.linalg.block_diag(*blocks)
        self.p_drawn = np.concatenate([m.p for m in self.models])
        self.p_rest = self.p_drawn if rest == "drawn" else np.zeros_like(self.p_drawn)
        self.size = max(g.size for g in self.generators)

    def curves(self, p):
        """The two solver.Curve at state p (new copies)."""
        out = []
        for k, m in enumerate(self.models):
            c = m.copy()
            c.p = p[self.offsets[k]:self.offsets[k + 1]]
            out.append(c)
        return out

    def admissible(self, p):
        """q of the admissible state nearest to p."""
        return np.linalg.lstsq(self.G, p - self.q0, rcond=None)[0]


def _check_consistent(constraints):
    info = constraints.info
    if info.get("violated"):
        raise CrossSectionError("the generators' constraints contradict each other: %s"
                                % "; ".join(str(v) for v in info["violated"]))


def spring_terms(system, p, surface_springs, jacobian=True):
    """(energy, residuals r (k,), A = ∂r/∂p (k, N) or None) of all springs,
    r = √k (point - target)."""
    profile_curve, trajectory_curve = system.curves(p)
    rows, values = [], []
    for k, (g, curve) in enumerate(zip(system.generators, (profile_curve, trajectory_curve))):
        start = system.offsets[k]
        for u, target, stiffness in g.springs:
            root = np.sqrt(stiffness)
            values.append(root * (curve.evaluate(u) - target))
            if jacobian:
                A = np.zeros((3, p.size))
                A[:, start:start + 4 * curve.ncp] = root * curve.jacobian(u)
                rows.append(A)
    if surface_springs:
        surface = system.builder.surface(profile_curve, trajectory_curve)
        if jacobian:  # weights are frozen here: their columns are not needed
            D = system.builder.net_jacobian(profile_curve, trajectory_curve, weights=False)
        for u, v, target, stiffness in surface_springs:
            root = np.sqrt(stiffness)
            values.append(root * (surface.evaluate(u, v) - target))
            if jacobian:
                rows.append(root * (surface.jacobian(u, v) @ D))  # chain rule: J_S D
    if not values:
        return 0.0, np.zeros(0), (np.zeros((0, p.size)) if jacobian else None)
    r = np.concatenate(values)
    return 0.5 * float(r @ r), r, (np.vstack(rows) if jacobian else None)


def energy(system, p, surface_springs):
    e = p - system.p_rest
    springs, _, _ = spring_terms(system, p, surface_springs, jacobian=False)
    return 0.5 * float(e @ system.K @ e) + springs


def solve(system, surface_springs, tolerance=1e-10, max_iterations=200):
    """Equilibrium state p and a report dict (iterations, converged, step, energy)."""
    G = system.G
    q = system.admissible(system.p_drawn)
    p = G @ q + system.q0
    step_norm = np.inf
    for iteration in range(1, max_iterations + 1):
        e = p - system.p_rest
        spring_energy, r, A = spring_terms(system, p, surface_springs)
        current = 0.5 * float(e @ system.K @ e) + spring_energy
        gradient = G.T @ (system.K @ e + A.T @ r)
        hessian = G.T @ (system.K + A.T @ A) @ G
        step = -np.linalg.lstsq(hessian, gradient, rcond=1e-13)[0]
        lam = 1.0
        while True:
            trial_q = q + lam * step
            trial_p = G @ trial_q + system.q0
            trial = energy(system, trial_p, surface_springs)
            if trial <= current or lam < 1e-10:
                break
            lam *= 0.5
        step_norm = float(np.linalg.norm(G @ (lam * step)))
        q, p = trial_q, trial_p
        if step_norm <= tolerance * system.size:
            return p, {"iterations": iteration, "converged": True, "step": step_norm,
                       "energy": trial}
    return p, {"iterations": max_iterations, "converged": False, "step": step_norm,
               "energy": energy(system, p, surface_springs)}
