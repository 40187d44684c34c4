# SPDX-License-Identifier: GPL-3.0-or-later
"""Generalized cylinders: a D-NURBS profile swept along a D-NURBS trajectory
(paper §7.5, Fig. 4): ``dn.sweep``.

The surface's net is the tensor product of the two nets with the profile
placed in the trajectory's moving frame at each trajectory control point
(``_sweep_net``): nP x nT control points (a closed 6-point profile along a
5-point trajectory: the 30-point generalized cylinder of Fig. 4). The profile
is taken where it is drawn, relative to the trajectory's start; the frame is
rotation-minimizing (``frame="rotation-minimizing"``, the default, turning
the sections with the trajectory without twist) or fixed
(``frame="translate"``, every section a translated copy of the profile).
Exactly: S(u, v) = T(v) + F(v) (P(u) - T(v0)), F the rational blend of the
control-point frames, which is the rigid sweep wherever those frames agree
(straight trajectories, translation) and close to it elsewhere (see
``_sweep_net`` and docs/cross_sections.md for the measured distortion).

Generators are D-NURBS curves (``generators.Generator``): springs on them and
on the surface itself deform them (chain rule through the net), constraints
hold them. The result is a closed solid (planar caps at the ends of an open
trajectory; none along a closed one) or, with ``solid=False``, the face.
"""

import numpy as np

from ._cross_section import build
from ._curve_samples import first_crossing, plane_fit, sample_parameters, sample_points
from ._cross_section_errors import CrossSectionError, GeneratorError
from ._frames import transport
from ._sweep_net import FRAMES, sweep_net_jacobian, sweep_surface
from .generators import as_generator

PLANE_TOLERANCE = 1e-7  # relative to the curve's size


class SweepBuilder:
    """The sweep construction for ``_cross_section.build``."""

    what = "the sweep"

    def __init__(self, frame="rotation-minimizing"):
        if frame not in FRAMES:
            raise CrossSectionError("the sweep: frame must be one of %s, got %r" % (", ".join(FRAMES), frame))
        self.frame = frame

    def generators(self, profile, trajectory):
        return as_generator(profile, "profile"), as_generator(trajectory, "trajectory")

    def check_solid(self, profile, trajectory):
        if not profile.closed:
            raise GeneratorError("the sweep: the %s is open; a swept solid needs a closed profile "
                                 "(turn solid off for an open surface)" % profile.name)
        if not trajectory.closed:
            deviation = _planarity(profile.curve)
            if deviation is not None:
                raise GeneratorError("the sweep: the %s is not planar (it leaves its plane by %.4g mm), "
                                     "so the ends of the sweep cannot be capped" % (profile.name, deviation))

    def add_constraints(self, constraints, models):
        """The profile stays attached to the trajectory's start c = T(v0): its control
        points' centroid keeps its drawn offset from c (so a free profile cannot slide
        off the spine at no cost), and a planar profile stays in its plane, moved
        with c (so the ends can still be capped). Linear with frozen weights."""
        profile, trajectory = models
        nP = profile.ncp
        v0 = trajectory.domain(0)[0]
        Jc = trajectory.jacobian(v0)
        Jc[:, 3::4] = 0.0  # weights frozen: c moves with the positions
        c = trajectory.evaluate(v0)
        poles = profile.poles
        start_P, start_T = constraints.dof(0, 0, model=0), constraints.dof(0, 0, model=1)
        A = np.zeros((3, constraints.ndof))
        for i in range(nP):
            A[:, start_P + 4 * i:start_P + 4 * i + 3] = np.eye(3) / nP
        A[:, start_T:start_T + Jc.shape[1]] = -Jc
        constraints.linear(A, -(poles.mean(axis=0) - c), label="profile attached to the trajectory")
        if _planarity(profile) is not None:
            return
        _, normal, _ = plane_fit(poles)
        rows = np.zeros((nP, constraints.ndof))
        for i in range(nP):
            rows[i, start_P + 4 * i:start_P + 4 * i + 3] = normal
            rows[i, start_T:start_T + Jc.shape[1]] = -(normal @ Jc)
        constraints.linear(rows, -((poles - c) @ normal), label="profile in its plane")

    def surface(self, profile_curve, trajectory_curve):
        return sweep_surface(profile_curve, trajectory_curve, self.frame)

    def net_jacobian(self, profile_curve, trajectory_curve, weights=True):
        return sweep_net_jacobian(profile_curve, trajectory_curve, self.frame, weights)

    def check(self, profile_curve, trajectory_curve, stage, names=("profile", "trajectory")):
        when = "" if stage == "drawn" else " once the springs have pulled it"
        profile = sample_points(profile_curve, sample_parameters(profile_curve))
        trajectory = sample_points(trajectory_curve, sample_parameters(trajectory_curve))
        _check_simple(profile, profile_curve, names[0] + when)
        _check_simple(trajectory, trajectory_curve, names[1] + when)
        if self.frame == "rotation-minimizing":
            _check_fold(profile, trajectory_curve, names[1] + when)


def _size(points):
    return max(float(np.linalg.norm(np.ptp(points, axis=0))), 1e-9)


def _planarity(curve):
    """None if the curve's control polygon is planar, else its distance from its best plane."""
    poles = curve.poles
    _, _, deviation = plane_fit(poles)
    return None if deviation <= PLANE_TOLERANCE * max(1.0, _size(poles)) else deviation


def _check_simple(points, curve, name):
    """A planar curve must not cross itself (checked in its plane)."""
    centroid, normal, deviation = plane_fit(points)
    if deviation > PLANE_TOLERANCE * max(1.0, _size(points)):
        return  # a space curve: crossings are not generic, and not checked
    e1 = np.cross(normal, np.eye(3)[int(np.argmin(np.abs(normal)))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    flat = np.stack([(points - centroid) @ e1, (points - centroid) @ e2], axis=1)
    if first_crossing(flat, curve.periodic) is not None:
        raise GeneratorError("the sweep: the %s crosses itself: the surface would cut itself" % name)


def _check_fold(profile_points, trajectory_curve, name):
    """The rotation-minimizing sweep folds where the profile reaches beyond the
    trajectory's centre of curvature: κ n · R(v)(P(u) - c) >= 1."""
    grid, rotations = transport(trajectory_curve, name=name)
    d = np.array([trajectory_curve.derivatives(v, order=2) for v in grid])
    c = trajectory_curve.evaluate(trajectory_curve.domain(0)[0])
    speed2 = np.sum(d[:, 1] ** 2, axis=1)
    t = d[:, 1] / np.sqrt(speed2)[:, None]
    kappa = (d[:, 2] - np.sum(d[:, 2] * t, axis=1)[:, None] * t) / speed2[:, None]  # curvature vector
    reach = np.einsum("ga,gab,kb->gk", kappa, rotations, profile_points - c)
    worst = np.unravel_index(int(np.argmax(reach)), reach.shape)
    if reach[worst] >= 1.0:
        radius = 1.0 / float(np.linalg.norm(kappa[worst[0]]))
        raise GeneratorError("the sweep folds onto itself: the %s bends with radius %.4g mm near "
                             "v = %.3g, tighter than the profile reaches toward its centre of "
                             "curvature (%.4g mm)" % (name, radius, grid[worst[0]], reach[worst] * radius))


def sweep_result(profile, trajectory, frame="rotation-minimizing", springs=(), solid=True, rest="drawn",
                 tolerance=1e-10, max_iterations=200):
    """The sweep as a ``CrossSectionResult`` (shape, surface, deformed generators, report).

    Parameters as for :func:`sweep`."""
    return build(SweepBuilder(frame), profile, trajectory, springs=springs, solid=solid, rest=rest,
                 tolerance=tolerance, max_iterations=max_iterations)


def sweep(profile, trajectory, frame="rotation-minimizing", springs=(), solid=True, rest="drawn",
          tolerance=1e-10, max_iterations=200):
    """A generalized cylinder: ``profile`` swept along ``trajectory``, as a Part shape.

    Parameters
    ----------
    profile : Part.Edge, Part.Wire, list of edges, Part curve or generators.Generator
        The cross-section, where it is drawn (usually at the trajectory's start).
    trajectory : same types
        The path; regular (no cusps).
    frame : "rotation-minimizing" (default) or "translate"
        How the sections turn along the trajectory.
    springs : list of (u, v, target, stiffness)
        Springs on the surface (u along the profile, v along the trajectory,
        both in [0, 1]); their forces deform the generators (chain rule).
    solid : bool
        True (default): a closed solid (needs a closed profile; planar caps at
        the ends of an open trajectory). False: the B-spline face.
    rest : "drawn" or "none"
        What the generators' internal energy (eq. 15) measures: the change
        from the drawn curves (default) or the curves themselves (the paper).

    Returns
    -------
    Part.Shape (Part.Solid, or Part.Face with ``solid=False``).

    Raises
    ------
    GeneratorError, CrossSectionError (both ValueError) naming the problem.
    """
    return sweep_result(profile, trajectory, frame, springs, solid, rest, tolerance, max_iterations).shape


def sweep_simulation(profile, trajectory, frame="rotation-minimizing", rest="drawn", **options):
    """A ``CrossSectionSimulation`` of the sweep's generators (dn.solver.Simulation
    options: dt, scheme, weights, ...): add surface springs, step, read ``surface``."""
    from ._dynamics import CrossSectionSimulation
    return CrossSectionSimulation(SweepBuilder(frame), profile, trajectory, rest=rest, **options)
