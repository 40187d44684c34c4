# SPDX-License-Identifier: GPL-3.0-or-later
"""Interactive dynamics of two D-NURBS generators and the surface they make.

The generators are one multi-patch ``dn.solver.Simulation`` (eqs. 29-31 by
default): their own springs and constraints go to the solver as they are;
springs on the surface reach the generators as a generalized force through
the chain rule,

    f_p = Dᵀ J_S(u, v)ᵀ k (d - S(u, v)),    D = ∂p_S/∂p (the builder's net_jacobian),

recomputed from the current state before every step and handed to
``Simulation.set_generalized_force``. With ``rest="drawn"`` the force K p̂ (p̂
the drawn generators) is added as well, so that the internal energy measures
the change from the drawn shape, ½ (p - p̂)ᵀ K (p - p̂), as in the static
solve (_equilibrium).
"""

import numpy as np

from .. import solver
from ._cross_section import surface_springs
from ._cross_section_errors import CrossSectionError
from ._solid import closed_solid


class CrossSectionSimulation:
    """Generators of a sweep or swing in motion; pull the surface, the generators follow.

    Parameters
    ----------
    builder : sweep.SweepBuilder or swing.SwingBuilder
    profile, trajectory : Generator or Part input
    rest : "drawn" or "none"
    dt, scheme, weights, **options : as for dn.solver.Simulation
    """

    def __init__(self, builder, profile, trajectory, rest="drawn", dt=0.01, scheme="implicit",
                 weights="frozen", **options):
        if rest not in ("drawn", "none"):
            raise CrossSectionError("rest: must be 'drawn' or 'none', got %r" % (rest,))
        self.builder = builder
        self.generators = builder.generators(profile, trajectory)
        builder.check(self.generators[0].curve, self.generators[1].curve, "drawn",
                      tuple(g.name for g in self.generators))
        models = [g.curve.copy() for g in self.generators]
        constraints = solver.Constraints(models)
        if weights == "frozen":
            constraints.fix_weights()
        for k, g in enumerate(self.generators):
            g.add_constraints(constraints, k, weights=weights)
        builder.add_constraints(constraints, models)
        self.weights = weights
        self.sim = solver.Simulation(models, [g.material for g in self.generators], constraints, dt=dt,
                                     scheme=scheme, weights=weights, **options)
        for k, g in enumerate(self.generators):
            for u, target, stiffness in g.springs:
                self.sim.add_spring(u, target, stiffness, model=k)
        self.p_rest = np.concatenate([m.p for m in models]) if rest == "drawn" else None
        self._K = None
        self._springs = {}
        self._next = 0

    # --- surface springs ---------------------------------------------------------
    def add_surface_spring(self, u, v, target, stiffness):
        """A spring from the surface's material point (u, v) to ``target``; returns a handle."""
        (spring,) = surface_springs([(u, v, target, stiffness)], *self.generators, self.builder.what)
        self._next += 1
        self._springs[self._next] = spring
        return self._next

    def move_surface_spring(self, handle, target=None, u=None, v=None):
        old_u, old_v, old_target, k = self._spring(handle)
        new = (old_u if u is None else u, old_v if v is None else v,
               old_target if target is None else target, k)
        (self._springs[handle],) = surface_springs([new], *self.generators, self.builder.what)

    def remove_surface_spring(self, handle):
        self._spring(handle)
        del self._springs[handle]

    def _spring(self, handle):
        try:
            return self._springs[handle]
        except KeyError:
            raise CrossSectionError("no surface spring with handle %r" % (handle,)) from None

    # --- state -----------------------------------------------------------------
    @property
    def curves(self):
        """(profile, trajectory) as dn.solver.Curve at the current state."""
        return tuple(self.sim.models)

    @property
    def surface(self):
        """The current swept or swung dn.solver.Surface (exact net of the current generators)."""
        return self.builder.surface(*self.curves)

    def shape(self, solid=True):
        """The current Part shape (capped solid, or the face with ``solid=False``)."""
        face = self.surface.to_part().toShape()
        return closed_solid(face, self.builder.what) if solid else face

    def surface_gaps(self):
        """Distance (mm) of each surface spring's material point from its target."""
        s = self.surface
        return {h: float(np.linalg.norm(s.evaluate(u, v) - t)) for h, (u, v, t, _) in self._springs.items()}

    # --- forces and time ---------------------------------------------------------
    def generalized_force(self):
        """f (N,): the rest-shape term K p̂ plus the surface springs through the chain rule."""
        profile_curve, trajectory_curve = self.curves
        f = np.zeros(sum(4 * c.ncp for c in (profile_curve, trajectory_curve)))
        if self.p_rest is not None:
            f += self._stiffness() @ self.p_rest
        if self._springs:
            surface = self.builder.surface(profile_curve, trajectory_curve)
            D = self.builder.net_jacobian(profile_curve, trajectory_curve, weights=self.weights != "frozen")
            for u, v, target, k in self._springs.values():
                pull = k * (target - surface.evaluate(u, v))  # eq. (19) at the material point
                f += D.T @ (surface.jacobian(u, v).T @ pull)
        return f

    def _stiffness(self):
        if self._K is None or self.weights != "frozen":
            self._K = self.sim.matrix("K")  # constant while the weights are frozen
        return self._K

    def step(self, n=1):
        """Advance n steps, refreshing the surface springs' force before each; the
        last step's report."""
        report = {}
        for _ in range(int(n)):
            self.sim.set_generalized_force(self.generalized_force())
            report = self.sim.step(1)
        return report

    def relax(self, tol=1e-9, max_steps=20000):
        """Step until a step moves no control point by more than ``tol`` x the
        generators' size; dict with steps, converged, motion (mm, last step)."""
        size = max(g.size for g in self.generators)
        p = self.sim.p
        motion = np.inf
        for steps in range(1, int(max_steps) + 1):
            self.step(1)
            q = self.sim.p
            motion = float(np.max(np.abs(q - p)))
            p = q
            if motion <= tol * size:
                return {"steps": steps, "converged": True, "motion": motion}
        return {"steps": int(max_steps), "converged": False, "motion": motion}
