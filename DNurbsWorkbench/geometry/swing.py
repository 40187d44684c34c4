# SPDX-License-Identifier: GPL-3.0-or-later
"""Swung surfaces of D-NURBS generators (paper §7.5, Figs. 5 and 6): ``dn.swing``.

Piegl's swing of a profile P in the XZ plane and a trajectory T in the XY
plane is S(u, v) = (α P_x(u) T_x(v), α P_x(u) T_y(v), P_z(u)); its NURBS net is
computed exactly from the generators' nets (``_swing_net``): a profile of nP
and a trajectory of nT control points give nP x nT control points (two closed
cubic 7-point curves: the 49-point torus of Fig. 5; a closed 7-point
trajectory and an open 5-point profile: the 35-point wine glass of Fig. 6).

The generators are D-NURBS curves (``generators.Generator``): springs on them,
and springs on the surface itself, deform them (the surface's forces reach
them through the chain rule), constraints hold them; the profile keeps to the
XZ plane and the trajectory to the XY plane (their other coordinate does not
enter S). ``frame`` (a FreeCAD.Placement) puts the swing's axes elsewhere:
then the profile lies in the frame's XZ plane and the trajectory in its XY
plane.

The result is a closed solid (planar caps where the profile ends off the
axis) or, with ``solid=False``, the B-spline face.
"""

import numpy as np

from ._cross_section import build
from ._curve_samples import first_crossing, sample_derivatives, sample_parameters
from ._cross_section_errors import CrossSectionError, GeneratorError
from ._placed import placed_result, to_local
from ._swing_net import swing_net_jacobian, swing_surface
from .generators import as_generator

PLANE_TOLERANCE = 1e-7  # relative to the generator's size


class SwingBuilder:
    """The swing construction for ``_cross_section.build``."""

    what = "the swing"

    def __init__(self, alpha=1.0):
        try:
            alpha = float(alpha)
        except (TypeError, ValueError):
            raise CrossSectionError("the swing: alpha must be a number, got %r" % (alpha,)) from None
        if not np.isfinite(alpha) or alpha == 0:
            raise CrossSectionError("the swing: alpha must be finite and not 0, got %g" % alpha)
        self.alpha = alpha

    def generators(self, profile, trajectory):
        return as_generator(profile, "profile"), as_generator(trajectory, "trajectory")

    def check_solid(self, profile, trajectory):
        if not profile.closed and not trajectory.closed:
            raise GeneratorError("the swing: the %s is open; with an open %s a swung solid needs a "
                                 "closed trajectory (turn solid off for an open surface)"
                                 % (trajectory.name, profile.name))

    def add_constraints(self, constraints, models):
        """The profile stays in the XZ plane, the trajectory in the XY plane."""
        for i in range(models[0].ncp):
            constraints.fix_coordinates(i, "y", values=[0.0], model=0)
        for j in range(models[1].ncp):
            constraints.fix_coordinates(j, "z", values=[0.0], model=1)

    def surface(self, profile_curve, trajectory_curve):
        return swing_surface(profile_curve, trajectory_curve, self.alpha)

    def net_jacobian(self, profile_curve, trajectory_curve, weights=True):
        return swing_net_jacobian(profile_curve, trajectory_curve, self.alpha)  # exact and cheap

    # --- geometric checks --------------------------------------------------------
    def check(self, profile_curve, trajectory_curve, stage, names=("profile", "trajectory")):
        when = "" if stage == "drawn" else " once the springs have pulled it"
        if stage == "drawn":
            _check_plane(profile_curve, 1, "the %s must lie in the XZ plane (y = 0)" % names[0])
            _check_plane(trajectory_curve, 2, "the %s must lie in the XY plane (z = 0)" % names[1])
        profile = sample_derivatives(profile_curve, sample_parameters(profile_curve))
        trajectory = sample_derivatives(trajectory_curve, sample_parameters(trajectory_curve))
        _check_profile(profile, profile_curve, names[0] + when)
        _check_trajectory(trajectory, trajectory_curve, names[1] + when)
        if not _star_shaped(trajectory, trajectory_curve.periodic) and not _monotonic(profile[:, 1, 2]):
            raise GeneratorError(
                "the swing cuts itself: the %s%s does not turn steadily around the z axis (a ray "
                "from the axis meets it twice) and the %s does not rise steadily in z" %
                (names[1], when, names[0]))


def _size(curve):
    return max(float(np.linalg.norm(np.ptp(curve.poles, axis=0))), 1e-9)


def _check_plane(curve, axis, rule):
    reach = float(np.max(np.abs(curve.poles[:, axis])))
    if reach > PLANE_TOLERANCE * max(1.0, _size(curve)):
        raise GeneratorError("the swing: %s; it reaches %s = %.4g mm (draw it in that plane, or "
                             "give the swing a frame)" % (rule, "xyz"[axis], reach))


def _check_profile(samples, curve, name):
    xz = samples[:, 0, [0, 2]]
    hit = first_crossing(xz, curve.periodic)
    if hit is not None:
        raise GeneratorError("the swing: the %s crosses itself: the surface would cut itself" % name)
    x = xz[:, 0]
    tol = PLANE_TOLERANCE * max(1.0, _size(curve))
    if x.min() < -tol and x.max() > tol:
        raise GeneratorError("the swing: the %s crosses the axis (x = 0): the swung surface would cut "
                             "itself; keep the profile on one side of the axis" % name)
    inner = x if curve.periodic else x[1:-1]
    if np.any(np.abs(inner) <= tol):
        raise GeneratorError("the swing: the %s touches the axis (x = 0) %s: the surface would be "
                             "pinched there" % (name, "" if curve.periodic else "between its ends"))


def _check_trajectory(samples, curve, name):
    xy = samples[:, 0, :2]
    if first_crossing(xy, curve.periodic) is not None:
        raise GeneratorError("the swing: the %s crosses itself: the surface would cut itself" % name)
    tol = PLANE_TOLERANCE * max(1.0, _size(curve))
    if np.min(np.linalg.norm(xy, axis=1)) <= tol:
        raise GeneratorError("the swing: the %s passes through the axis (the origin of its XY "
                             "plane): the surface would collapse there" % name)


def _star_shaped(samples, closed):
    """True when the trajectory's polar angle changes monotonically by at most one turn."""
    x, d = samples[:, 0, :2], samples[:, 1, :2]
    turn = x[:, 0] * d[:, 1] - x[:, 1] * d[:, 0]  # r² dθ/dv
    scale = float(np.max(np.abs(turn))) or 1.0
    if turn.min() < -1e-12 * scale and turn.max() > 1e-12 * scale:
        return False
    angles = np.unwrap(np.arctan2(x[:, 1], x[:, 0]))
    total = abs(angles[-1] - angles[0])
    return total <= 2 * np.pi * (1 + 1e-9) if not closed else True


def _monotonic(dz):
    scale = float(np.max(np.abs(dz))) or 1.0
    return bool(np.all(dz > 1e-12 * scale) or np.all(dz < -1e-12 * scale))


def swing_result(profile, trajectory, alpha=1.0, springs=(), solid=True, rest="drawn", frame=None,
                 tolerance=1e-10, max_iterations=200):
    """The swing as a ``CrossSectionResult`` (shape, surface, deformed generators, report).

    Parameters as for :func:`swing`."""
    builder = SwingBuilder(alpha)
    profile, trajectory = builder.generators(profile, trajectory)
    local, springs, back = to_local(frame, profile, trajectory, springs)
    result = build(builder, local[0], local[1], springs=springs, solid=solid, rest=rest,
                   tolerance=tolerance, max_iterations=max_iterations)
    return placed_result(result, back)


def swing(profile, trajectory, alpha=1.0, springs=(), solid=True, rest="drawn", frame=None,
          tolerance=1e-10, max_iterations=200):
    """Piegl's swung surface of two D-NURBS generators, as a Part shape.

    Parameters
    ----------
    profile : Part.Edge, Part.Wire, list of edges, Part curve or generators.Generator
        In the XZ plane (of ``frame``); x > 0 or x < 0 only (it may end on the axis).
    trajectory : same types
        In the XY plane (of ``frame``), around the z axis.
    alpha : float
        Piegl's scale factor α (default 1).
    springs : list of (u, v, target, stiffness)
        Springs on the surface (u along the profile, v along the trajectory,
        both in [0, 1]); their forces deform the generators (chain rule).
    solid : bool
        True (default): a closed solid, capped where the profile ends off the
        axis; needs a closed trajectory or a closed profile. False: the face.
    rest : "drawn" or "none"
        What the generators' internal energy (eq. 15) measures: the change
        from the drawn curves (default) or, as in the paper, the curves
        themselves (then tension shrinks generators that are not held).
    frame : FreeCAD.Placement, optional
        The swing's coordinate system (default: the global one).

    Returns
    -------
    Part.Shape (Part.Solid, or Part.Face with ``solid=False``).

    Raises
    ------
    GeneratorError, CrossSectionError (both ValueError) naming the problem.
    """
    return swing_result(profile, trajectory, alpha, springs, solid, rest, frame, tolerance,
                        max_iterations).shape


def swing_simulation(profile, trajectory, alpha=1.0, rest="drawn", **options):
    """A ``CrossSectionSimulation`` of the swing's generators (dn.solver.Simulation
    options: dt, scheme, weights, ...): add surface springs, step, read ``surface``."""
    from ._dynamics import CrossSectionSimulation
    return CrossSectionSimulation(SwingBuilder(alpha), profile, trajectory, rest=rest, **options)
