# SPDX-License-Identifier: GPL-3.0-or-later
"""What sweeps and swings share: generators in, (deformed) generators, the exact
surface and the Part shape out.

A *builder* (sweep.SweepBuilder, swing.SwingBuilder) knows one construction:

    what                         "the sweep" / "the swing" (for messages)
    generators(profile, traj)    Generator pair with names and closedness checked
    check_solid(profile, traj)   raises when no solid can enclose a volume
    check(pc, tc, stage, names)  raises when the curves give a bad surface
    add_constraints(c, models)   constraints of the construction itself
    surface(pc, tc)              solver.Surface, exact net of the two curves
    net_jacobian(pc, tc)         D = ∂p_S/∂[p_P, p_T] (4 nP nT, 4 nP + 4 nT)

``build`` relaxes the generators when springs or constraints act on them
(_equilibrium), builds the surface net from the resulting curves, and makes
a face or a capped solid.
"""

import numpy as np

from ._equilibrium import GeneratorSystem, solve
from ._cross_section_errors import CrossSectionError
from ._solid import closed_solid


class CrossSectionResult:
    """Outcome of a sweep or swing.

    shape       Part.Shape: a solid (``solid=True``) or the B-spline face
    surface     dn.solver.Surface: the exact D-NURBS surface (u profile, v trajectory)
    profile, trajectory   dn.solver.Curve: the generators it was built from
                (deformed by the springs, if any)
    report      dict: iterations, converged, step, energy, surface_gaps_before/after
                (mm, per surface spring), generator_gaps_before/after, notes
    """

    def __init__(self, shape, surface, profile, trajectory, report):
        self.shape = shape
        self.surface = surface
        self.profile = profile
        self.trajectory = trajectory
        self.report = report


def surface_springs(springs, profile, trajectory, what):
    """Checked [(u, v, target (3,), stiffness)] from (u, v, target, stiffness) tuples;
    u runs along the profile, v along the trajectory, both in [0, 1]."""
    out = []
    for n, spring in enumerate(springs, start=1):
        try:
            u, v, target, stiffness = spring
            u, v, stiffness = float(u), float(v), float(stiffness)
            target = np.array([float(target[0]), float(target[1]), float(target[2])])
        except (TypeError, ValueError, IndexError):
            raise CrossSectionError("%s: surface spring %d must be (u, v, target, stiffness), got %r"
                                    % (what, n, spring)) from None
        u = _wrap(u, profile.closed, "u", n, what)
        v = _wrap(v, trajectory.closed, "v", n, what)
        if not stiffness > 0 or not np.all(np.isfinite(target)):
            raise CrossSectionError("%s: surface spring %d needs a finite target and stiffness > 0 "
                                    "(stiffness %g)" % (what, n, stiffness))
        out.append((u, v, target, stiffness))
    return out


def _wrap(x, periodic, name, n, what):
    if periodic:
        return x - np.floor(x)
    if not 0.0 <= x <= 1.0:
        raise CrossSectionError("%s: surface spring %d at %s = %g lies outside the surface (%s runs "
                                "from 0 to 1)" % (what, n, name, x, name))
    return x


def build(builder, profile, trajectory, springs=(), solid=True, rest="drawn", tolerance=1e-10,
          max_iterations=200):
    """CrossSectionResult of ``builder`` applied to two generators (Generator or Part input)."""
    profile, trajectory = builder.generators(profile, trajectory)
    springs = surface_springs(springs, profile, trajectory, builder.what)
    if solid:
        builder.check_solid(profile, trajectory)
    names = (profile.name, trajectory.name)
    builder.check(profile.curve, trajectory.curve, "drawn", names)
    acted_on = springs or profile.has_forces or trajectory.has_forces or \
        profile.has_constraints or trajectory.has_constraints or rest != "drawn"
    report = {"iterations": 0, "converged": True, "step": 0.0, "energy": 0.0, "notes": []}
    drawn = builder.surface(profile.curve, trajectory.curve)
    if acted_on:
        system = GeneratorSystem(builder, profile, trajectory, rest)
        p, outcome = solve(system, springs, tolerance, max_iterations)
        report.update(outcome)
        if not outcome["converged"]:
            raise CrossSectionError("%s: the generators reach no equilibrium in %d iterations (last "
                                    "step %.3g mm); hold them (fixed points) or soften the springs"
                                    % (builder.what, max_iterations, outcome["step"]))
        profile_curve, trajectory_curve = system.curves(p)
        builder.check(profile_curve, trajectory_curve, "deformed", names)
    else:
        profile_curve, trajectory_curve = profile.curve.copy(), trajectory.curve.copy()
    surface = builder.surface(profile_curve, trajectory_curve)
    report["surface_gaps_before"] = _gaps(drawn, springs)
    report["surface_gaps_after"] = _gaps(surface, springs)
    report["generator_gaps_before"] = [profile.spring_gaps(), trajectory.spring_gaps()]
    report["generator_gaps_after"] = [profile.spring_gaps(profile_curve),
                                      trajectory.spring_gaps(trajectory_curve)]
    face = surface.to_part().toShape()
    shape = closed_solid(face, builder.what) if solid else face
    return CrossSectionResult(shape, surface, profile_curve, trajectory_curve, report)


def _gaps(surface, springs):
    return [float(np.linalg.norm(surface.evaluate(u, v) - t)) for u, v, t, _ in springs]
