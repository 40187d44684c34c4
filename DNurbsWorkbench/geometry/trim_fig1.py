# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's Fig. 1 as runnable examples: trimmed D-NURBS surfaces deformed by a spring.

(a) a triangular surface: a flat bicubic patch trimmed by three linear D-NURBS
    curves of 4 control points each;
(b) an annular surface: a flat bicubic patch trimmed by two circular D-NURBS
    curves of 25 control points each (rational quadratic, 12 arcs of 30 deg).

Each is held along part of its rim and pulled by one spring; the motion is
simulated from rest with the implicit scheme (eq. 29) and a trimmed face is
kept at each snapshot. ``examples/trim_fig1.py`` runs both and writes the
faces (BREP), a FreeCAD document and, in the GUI, pictures.
"""

import math

import numpy as np

from .trim import TrimmedModel, surface_model

#: steps of dt after which a snapshot is taken (0: the rest shape)
SNAPSHOTS = (0, 2, 5, 10, 20, 40, 80)
DT = 0.05
# A sheet that resists bending more than stretching (a thin plate), per unit
# parameter area; the springs' stiffness is relative to these.
MATERIAL = {"mass": 1.0, "damping": 2.0, "tension": (0.02, 0.02), "rigidity": (1.0, 1.0, 1.0)}


def flat_patch(poles_per_side, size, knots_per_side):
    """A flat bicubic Part.BSplineSurface over [0, size]^2 mm whose parameters are
    (x, y) / size * knots_per_side: Greville poles make the map exactly linear."""
    import FreeCAD
    import Part

    n, p = poles_per_side, 3
    spans = n - p
    knots = [knots_per_side * k / spans for k in range(spans + 1)]
    full = [knots[0]] * (p + 1) + knots[1:-1] + [knots[-1]] * (p + 1)
    greville = [sum(full[i + 1:i + p + 1]) / p for i in range(n)]
    scale = size / knots_per_side
    poles = [[FreeCAD.Vector(scale * greville[i], scale * greville[j], 0.0) for j in range(n)]
             for i in range(n)]
    mults = [p + 1] + [1] * (spans - 1) + [p + 1]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, mults, mults, knots, knots, False, False, p, p)
    return surface


def linear_trim_curve(a, b):
    """A cubic D-NURBS curve of 4 control points on the segment a -> b (z = 0), uniformly
    parametrized: the paper's "linear curve with 4 control points"."""
    from .. import solver

    poles = [np.r_[(1 - t) * np.asarray(a) + t * np.asarray(b), 0.0] for t in (0, 1 / 3, 2 / 3, 1)]
    return solver.Curve(poles, np.ones(4), [0, 0, 0, 0, 1, 1, 1, 1], 3)


def circular_trim_curve(center, radius, arcs=12):
    """An exact circle as a rational quadratic D-NURBS curve of 2 arcs + 1 control points
    (25 for 12 arcs of 30 deg), counter-clockwise, z = 0."""
    from .. import solver

    half = math.pi / arcs
    poles, weights = [], []
    for k in range(2 * arcs + 1):
        angle = k * half
        r = radius if k % 2 == 0 else radius / math.cos(half)
        poles.append([center[0] + r * math.cos(angle), center[1] + r * math.sin(angle), 0.0])
        weights.append(1.0 if k % 2 == 0 else math.cos(half))
    knots = [0.0] * 3 + [float(k) for k in range(1, arcs) for _ in range(2)] + [float(arcs)] * 3
    return solver.Curve(poles, weights, knots, 2)


def triangle_setup():
    """(surface, loops, held control points, spring) of Fig. 1(a)."""
    surface = flat_patch(7, 100.0, 4.0)
    corners = [(0.4, 0.4), (3.6, 0.4), (2.0, 3.6)]
    loops = [[linear_trim_curve(corners[k], corners[(k + 1) % 3]) for k in range(3)]]
    nv = surface.NbVPoles
    held = [i * nv + j for i in range(surface.NbUPoles) for j in (0, 1)]  # the two rows at v = 0
    spring = (2.0, 3.0, (50.0, 75.0, 30.0), 200.0)                         # lift the apex 30 mm
    return surface, loops, held, spring


def annulus_setup():
    """(surface, loops, held control points, spring) of Fig. 1(b)."""
    surface = flat_patch(8, 100.0, 5.0)
    loops = [circular_trim_curve((2.5, 2.5), 2.2), circular_trim_curve((2.5, 2.5), 1.0)]
    poles = np.array([[[q.x, q.y] for q in row] for row in surface.getPoles()]).reshape(-1, 2)
    radius = np.hypot(poles[:, 0] - 50.0, poles[:, 1] - 50.0)
    held = list(np.flatnonzero(radius > 40.0))                             # the outer rim
    spring = (3.7, 2.5, (74.0, 50.0, 25.0), 200.0)                         # lift the inner rim
    return surface, loops, held, spring


def run(setup, snapshots=SNAPSHOTS, dt=DT, **trim_options):
    """Simulate one example; dict with the trimmed ``faces`` at each snapshot (the rest
    shape first), ``steps``, ``energy`` per snapshot, ``trim`` statistics and the
    final spring gap (mm)."""
    from .. import solver

    surface, loops, held, (u, v, target, stiffness) = setup
    model, _ = surface_model(surface)
    trim = TrimmedModel(model, loops, **trim_options)
    constraints = trim.constraints()
    constraints.fix(np.asarray(held, dtype=int))
    material = solver.Material(**MATERIAL)
    sim = trim.simulation(material, constraints, dt=dt)
    trim.require_inside(u, v, "the spring")
    sim.add_spring(u, v, target, stiffness)
    faces, energies, done = [], [], 0
    for step in snapshots:
        if step > done:
            sim.step(step - done)
            done = step
        faces.append(trim.face(sim.model))
        energies.append(sim.energy())
    gap = float(np.linalg.norm(sim.model.evaluate(u, v) - np.asarray(target)))
    return {"faces": faces, "steps": list(snapshots), "energy": energies,
            "trim": trim.statistics(), "spring_gap": gap, "spring_point": (u, v),
            "spring_target": tuple(target), "model": sim.model, "trimmed": trim}


def triangle(**options):
    """Fig. 1(a): the triangular surface (see ``run``)."""
    return run(triangle_setup(), **options)


def annulus(**options):
    """Fig. 1(b): the annular surface (see ``run``)."""
    return run(annulus_setup(), **options)
