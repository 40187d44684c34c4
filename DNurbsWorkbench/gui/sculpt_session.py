# SPDX-License-Identifier: GPL-3.0-or-later
"""The live simulation behind the sculpt mode: one D-NURBS surface feature in motion.

The session starts from what the feature shows (its relaxed surface, the
equilibrium of its springs), holds the same boundary rows, and adds the
feature's springs as *pinned* springs. Sculpting adds springs: the one the
mouse holds (the *active* spring, eq. 19, its target under the cursor) and the
ones pinned on release. The implicit scheme (eq. 29) advances it one time step
per frame; weights are frozen or dynamic (section 5.4) as chosen.

What the session keeps (``assignments``) follows the feature's own recompute
semantics (features/sculpt.py): the shape is the equilibrium of the source's
boundary under the material and the springs, so OK writes the material and the
weights mode, and the pinned springs as the feature's spring lists; a recompute
then reproduces the shape the session settles to. A spring let go (not pinned)
leaves no trace: the surface swings back to the equilibrium without it.

Nothing here touches the document: the mode (sculpt_mode.py) writes the
assignments in one transaction.
"""

import time

import numpy as np

from ..features._sculpt_relax import held_control_points
from ..features.sculpt import read_setup
from .sculpt_mesh import SurfaceGrid

#: Time step of the implicit scheme, in the time units of the material's mass and
#: damping densities; every frame advances the motion by one step.
DEFAULT_DT = 0.05
DEFAULT_STIFFNESS = 100.0
#: Inertia of the dynamic weights, as a multiple of their share of M and D
#: (solver.Simulation's weight_inertia, default 10). It changes no equilibrium;
#: at 10 a dragged 20 x 20 net throws its weights between the lower bound and 15
#: within a second, each step needing sub-steps and several CG rounds (3x the
#: time); at 100 they move smoothly (0.3 to 1.3) at the cost of one step.
WEIGHT_INERTIA = 100.0


class SculptSessionError(ValueError):
    """The feature cannot be sculpted (no surface, invalid, ...); the text says why."""


class SessionSpring:
    """A spring of the session: material point (u, v), target (3,), stiffness, solver handle."""

    def __init__(self, u, v, target, stiffness, handle, pinned):
        self.u, self.v = float(u), float(v)
        self.target = np.array(target, dtype=float)
        self.stiffness = float(stiffness)
        self.handle = handle
        self.pinned = pinned  # it stays when the mouse lets go


class SculptSession:
    """Simulation, springs and material of one sculpt session on ``obj``.

    ``obj`` is a DNurbsSculpt feature on a B-spline face; ``solver`` the facade
    (features._solver.require_solver()). ``weights`` "frozen" or "dynamic"
    (default: the feature's Weights).

    Threads: a step may run in a worker thread (``start_step``/``finish_step``;
    the solver releases the GIL) while the GUI draws the previous state. So
    that the two never touch the simulation at once, every change (springs,
    material, weights, time step) is queued and applied between steps, and
    everything the GUI reads (``p``, ``model``) is a snapshot of the last
    finished step. ``step()`` does the same in the calling thread.
    """

    def __init__(self, obj, solver, weights=None, dt=DEFAULT_DT, threads=1, quadrature=None,
                 weight_inertia=WEIGHT_INERTIA):
        self.obj = obj
        self.solver = solver
        setup = read_setup(obj)  # ValueError naming a bad property
        if not setup.is_surface:
            raise SculptSessionError(f"{obj.Label}: sculpting works on surfaces; "
                                     "this D-NURBS feature is a curve")
        self.surface = solver.Surface.from_part(current_surface(obj))
        if self.surface.counts != (setup.geometry.NbUPoles, setup.geometry.NbVPoles):
            raise SculptSessionError(f"{obj.Label}: its shape does not match its source; "
                                     "recompute it first")
        self.spread = setup.spread
        self.material = dict(setup.material)
        self.held = held_control_points(setup, [])
        self.weights = setup.weights if weights is None else weights
        self.dt = dt
        self.threads = threads
        # degree + 1 Gauss points integrate the matrices of a non-rational B-spline
        # exactly (the solver's default, degree + 2, is for rational ones): a third
        # less work per step with dynamic weights, for an approximation only where the
        # weights vary, and the kept result is recomputed by the feature anyway.
        self.quadrature = quadrature or [self.surface.degree_u + 1, self.surface.degree_v + 1]
        self.weight_inertia = weight_inertia
        self.stiffness = DEFAULT_STIFFNESS
        self.springs = [SessionSpring(u, v, target, k, None, pinned=True)
                        for u, v, target, k in setup.springs]
        self.active = None
        self.grid = SurfaceGrid(self.surface, solver)
        self.last_step = {}
        self._pending = []        # changes to apply to the simulation before the next step
        self._future = None       # the step running in the worker, if any
        self.model = self.surface.copy()  # snapshot the GUI reads
        self._build(self.surface.p)

    # --- the simulation (only between steps) ------------------------------------------
    def _build(self, p):
        """A new simulation at rest at coordinates p, with every spring."""
        model = self.surface.copy()
        model.p = p
        constraints = self.solver.Constraints(model)
        if self.held:
            # Held rows keep the start's positions (identical to the source's there).
            constraints.fix(self.held)
        self.simulation = self.solver.Simulation(
            model, self.solver.Material(**self.material), constraints, dt=self.dt,
            scheme="implicit", weights=self.weights, threads=self.threads,
            quadrature=self.quadrature, **self._weight_options())
        for spring in self.all_springs():
            self._attach(spring)

    def _weight_options(self):
        return {} if self.weight_inertia is None else {"weight_inertia": self.weight_inertia}

    # A spring's handle is (simulation, solver handle): a rebuilt simulation has new ones.
    def _attached(self, spring):
        return spring.handle is not None and spring.handle[0] is self.simulation

    def _attach(self, spring):
        if not self._attached(spring):
            spring.handle = (self.simulation, self.simulation.add_spring(
                spring.u, spring.v, spring.target, spring.stiffness, self.spread))

    def _detach(self, spring):
        if self._attached(spring):
            self.simulation.remove_spring(spring.handle[1])
        spring.handle = None

    def _move(self, spring):
        if self._attached(spring):
            self.simulation.move_spring(spring.handle[1], target=spring.target)

    def _later(self, change):
        self._pending.append(change)

    def _apply_pending(self):
        pending, self._pending = self._pending, []
        for change in pending:
            change()

    def all_springs(self):
        return self.springs + ([self.active] if self.active is not None else [])

    # --- stepping ---------------------------------------------------------------------
    def step(self):
        """One time step in this thread; returns the solver's report (dict)."""
        self.wait()
        self._apply_pending()
        return self._took(self._timed_step())

    def start_step(self, executor, on_done=None):
        """Start one time step in ``executor`` (one worker thread); False if one runs.
        ``on_done()`` is called when it ends, in the worker thread."""
        if self._future is not None:
            return False
        self._apply_pending()
        self._future = executor.submit(self._timed_step)
        if on_done is not None:
            self._future.add_done_callback(lambda _future: on_done())
        return True

    @property
    def stepping(self):
        return self._future is not None

    def step_done(self):
        return self._future is None or self._future.done()

    def finish_step(self):
        """The report of the step started last (waiting for it); re-raises its error."""
        future, self._future = self._future, None
        if future is None:
            return None
        return self._took(future.result())

    def wait(self):
        """Let a running step finish (its result is kept, its error dropped)."""
        if self._future is not None:
            try:
                self.finish_step()
            except (RuntimeError, ValueError):
                pass

    def _timed_step(self):
        started, cpu = time.perf_counter(), time.thread_time()
        report = self.simulation.step(1)
        report["seconds"] = time.perf_counter() - started  # the step's own time,
        report["cpu_seconds"] = time.thread_time() - cpu  # and the CPU it got in it
        return report

    def _took(self, report):
        self.last_step = report
        self.model.p = self.simulation.p
        return report

    @property
    def p(self):
        """Coordinates after the last finished step (flat [x, y, z, w] per control point)."""
        return self.model.p

    def points_and_normals(self):
        """The display grid of the current surface: (points (k, 3), normals (k, 3))."""
        return self.grid.points_and_normals(self.model.p)

    # --- springs (the GUI's side; the simulation follows before the next step) ---------
    def grab(self, u, v):
        """Hold the material point (u, v) with a new spring, its target where the point is."""
        self.release(pin=False)
        spring = SessionSpring(u, v, self.model.evaluate(u, v), self.stiffness, None,
                               pinned=False)
        self.active = spring
        self._later(lambda: self._attach(spring))
        return spring

    def grab_pinned(self, index):
        """Hold pinned spring ``index`` again (it stays pinned when let go)."""
        self.release(pin=False)
        self.active = self.springs.pop(index)
        return self.active

    def drag(self, target):
        """Move the held spring's target (3,)."""
        spring = self.active
        if spring is None:
            return
        spring.target = np.array(target, dtype=float)
        self._later(lambda: self._move(spring))

    def release(self, pin=False):
        """Let the held spring go; it stays as a pinned spring if ``pin`` or it was one."""
        spring, self.active = self.active, None
        if spring is None:
            return
        if pin or spring.pinned:
            spring.pinned = True
            self.springs.append(spring)
        else:
            self._later(lambda: self._detach(spring))

    def clear_pinned(self):
        """Remove every pinned spring (the feature's too: OK then writes none)."""
        removed, self.springs = self.springs, []

        def remove():
            for spring in removed:
                self._detach(spring)
        self._later(remove)

    def set_stiffness(self, stiffness):
        """Stiffness of the held spring and of the springs made from now on."""
        if not stiffness > 0:
            raise ValueError(f"spring stiffness must be > 0 (it is {stiffness:g})")
        self.stiffness = float(stiffness)
        spring = self.active
        if spring is None:
            return
        spring.stiffness = self.stiffness

        def replace():
            self._detach(spring)
            if spring is self.active or spring in self.springs:
                self._attach(spring)
        self._later(replace)

    # --- material, weights, time step ------------------------------------------------------
    def set_material(self, **changes):
        """Change densities while moving (mass, damping, tension (a11, a22), rigidity
        (b11, b12, b22)); the motion restarts from rest (solver.Simulation.set_material)."""
        material = dict(self.material, **changes)
        check_material(material)
        self.material = material
        self._later(lambda: self.simulation.set_material(self.solver.Material(**material)))

    def set_weights(self, weights):
        """Switch between "frozen" and "dynamic" weights, from the current shape at rest."""
        if weights not in ("frozen", "dynamic"):
            raise ValueError(f"weights must be 'frozen' or 'dynamic', not {weights!r}")
        if weights != self.weights:
            self.weights = weights
            self._later(lambda: self._build(self.simulation.p))

    def set_dt(self, dt):
        if not dt > 0:
            raise ValueError(f"the time step must be > 0 (it is {dt:g})")
        self.dt = float(dt)
        self._later(lambda: setattr(self.simulation, "dt", self.dt))

    def applied(self):
        """Apply the queued changes now (after the running step); for tests and scripts."""
        self.wait()
        self._apply_pending()
        return self.simulation

    # --- keeping the result -------------------------------------------------------------
    def assignments(self):
        """{property: value} the feature needs to reproduce the session (see module doc)."""
        springs = self.springs + ([self.active] if self.active and self.active.pinned else [])
        tension, rigidity = self.material["tension"], self.material["rigidity"]
        return {
            "Mass": self.material["mass"], "Damping": self.material["damping"],
            "TensionU": tension[0], "TensionV": tension[1],
            "RigidityUU": rigidity[0], "RigidityUV": rigidity[1], "RigidityVV": rigidity[2],
            "Weights": self.weights.capitalize(),
            "SpringU": [s.u for s in springs], "SpringV": [s.v for s in springs],
            "SpringTarget": [tuple(float(x) for x in s.target) for s in springs],
            "SpringStiffness": [s.stiffness for s in springs],
        }


def check_material(material):
    """The feature's material rules (features/sculpt.py) on a material dict; ValueError."""
    if not material["mass"] > 0:
        raise ValueError(f"mass must be > 0 (it is {material['mass']:g})")
    if not material["damping"] >= 0:
        raise ValueError(f"damping must be >= 0 (it is {material['damping']:g})")
    densities = tuple(material["tension"]) + tuple(material["rigidity"])
    if not all(x >= 0 for x in densities):
        raise ValueError("tension and rigidity must be >= 0")
    if not any(x > 0 for x in densities):
        raise ValueError("tension or rigidity must be > 0 (with neither the surface has "
                         "no equilibrium)")


def current_surface(obj):
    """The B-spline surface ``obj`` shows now; SculptSessionError if it has none."""
    if not obj.isValid():
        raise SculptSessionError(f"{obj.Label} is invalid ({obj.getStatusString()}); "
                                 "fix it before sculpting")
    shape = obj.Shape
    if shape.isNull() or len(shape.Faces) != 1:
        raise SculptSessionError(f"{obj.Label} has no surface to sculpt; recompute it first")
    surface = shape.Faces[0].Surface
    if type(surface).__name__ != "BSplineSurface":
        raise SculptSessionError(f"{obj.Label} does not show a B-spline surface")
    return surface
