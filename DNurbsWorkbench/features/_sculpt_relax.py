# SPDX-License-Identifier: GPL-3.0-or-later
"""Relaxing a B-spline surface or curve to D-NURBS equilibrium: Part geometry in and out.

This is the sculpt feature's computation without the document: the feature
(features/sculpt.py) reads its properties into a ``SculptSetup`` and calls
``relax``. The physics is the solver's (shared/API.md §1): the internal energy
of eq. (15) with the densities of ``Material``, Hookean springs from material
points to targets (eq. 19), boundary rows of control points held in place
(p = G q + q0, eq. 21), relaxed to static equilibrium.
"""

import math

# Boundary choice -> how many rows of control points along that side are held.
# One row holds the boundary curve; two also hold the cross-boundary tangent,
# so the relaxed patch stays G1 with whatever it was joined to.
ROWS_HELD = {"Free": 0, "Fixed": 1, "Fixed with tangent": 2}
SURFACE_SIDES = ("UMin", "UMax", "VMin", "VMax")
CURVE_SIDES = ("UMin", "UMax")


class SculptSetup:
    """Everything ``relax`` needs, in plain Python values.

    geometry   Part.BSplineSurface or Part.BSplineCurve: the rest of the model
    material   dict for solver.Material: mass, damping, tension, rigidity
               (surface: tension (a11, a22), rigidity (b11, b12, b22); curve: scalars)
    boundary   dict side -> choice of ROWS_HELD; sides SURFACE_SIDES or CURVE_SIDES
    springs    list of (u, v, target (x, y, z), stiffness); v is ignored for a curve
    spread     Gaussian width of every spring in parameter units (0: a point spring)
    weights    "frozen" or "dynamic" (solver.Simulation's weights)
    tolerance, max_steps   passed to Simulation.relax
    """

    def __init__(self, geometry, material, boundary, springs, spread=0.0, weights="frozen",
                 tolerance=1e-9, max_steps=100000):
        self.geometry = geometry
        self.material = material
        self.boundary = boundary
        self.springs = springs
        self.spread = spread
        self.weights = weights
        self.tolerance = tolerance
        self.max_steps = max_steps

    @property
    def is_surface(self):
        return hasattr(self.geometry, "NbUPoles")


def relax(setup, solver):
    """Relax ``setup`` with the solver facade ``solver``; return (geometry, report).

    The report holds the solver's ``steps``, ``converged``, ``residual``, the
    distances of the spring points to their targets before and after
    (``gaps_before``, ``gaps_after``, mm), and ``notes`` (list of str).
    """
    if setup.is_surface:
        model = solver.Surface.from_part(setup.geometry)
    else:
        model = solver.Curve.from_part(setup.geometry)
    notes = []
    constraints = solver.Constraints(model)
    held = held_control_points(setup, notes)
    if held:
        constraints.fix(held)
    material = solver.Material(**setup.material)
    simulation = solver.Simulation(model, material, constraints, weights=setup.weights)
    for u, v, target, stiffness in setup.springs:
        if setup.is_surface:
            simulation.add_spring(u, v, target, stiffness, setup.spread)
        else:
            simulation.add_spring(u, target, stiffness, setup.spread)
    gaps_before = spring_gaps(model, setup)
    outcome = simulation.relax(tol=setup.tolerance, max_steps=setup.max_steps)
    relaxed = simulation.model
    report = {"steps": outcome["steps"], "converged": bool(outcome["converged"]),
              "residual": float(outcome["residual"]), "gaps_before": gaps_before,
              "gaps_after": spring_gaps(relaxed, setup), "notes": notes}
    return relaxed.to_part(), report


def held_control_points(setup, notes):
    """Flat (row-major) indices of the control points the boundary choices hold."""
    geometry = setup.geometry
    if setup.is_surface:
        nu, nv = geometry.NbUPoles, geometry.NbVPoles
        periodic = {"U": geometry.isUPeriodic(), "V": geometry.isVPeriodic()}
        sides = SURFACE_SIDES
    else:
        nu, nv = geometry.NbPoles, 1
        periodic = {"U": geometry.isPeriodic()}
        sides = CURVE_SIDES
    held = set()
    for side in sides:
        rows = ROWS_HELD[setup.boundary[side]]
        if rows == 0:
            continue
        direction = side[0]
        if periodic[direction]:
            notes.append(f"{direction.lower()} is periodic: {side} has no boundary to hold")
            continue
        count = nu if direction == "U" else nv
        layers = range(rows) if side.endswith("Min") else range(count - rows, count)
        for layer in layers:
            if direction == "U":
                held.update(layer * nv + j for j in range(nv))
            else:
                held.update(i * nv + layer for i in range(nu))
    return sorted(held)


def spring_gaps(model, setup):
    """Distance (mm) from each spring's material point to its target."""
    gaps = []
    for u, v, target, _ in setup.springs:
        point = model.evaluate(u, v) if setup.is_surface else model.evaluate(u)
        gaps.append(math.dist([float(c) for c in point], target))
    return gaps
