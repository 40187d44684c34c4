# SPDX-License-Identifier: GPL-3.0-or-later
"""D-NURBS generator curves (paper §7.5): the profile and trajectory of sweeps and swings.

A ``Generator`` is a D-NURBS curve made exactly from edges (see
``_generator_curve``), open or closed (periodic), with everything that shapes
it physically:

* its material (mass, damping, tension α, rigidity β of eq. 15);
* spring forces pulling material points toward targets (eq. 19);
* constraints (p = G q + q0, eq. 21): fixed control points, material points
  held at positions, tangent directions held at material points, and
  coordinates every control point keeps (a swing keeps its profile in the XZ
  plane this way).

Parameters are normalized: u runs over [0, 1] along every generator (one period
for closed ones). Generators take part in a sweep or swing through
``geometry.sweep`` / ``geometry.swing``, which solve them together, as one
multi-patch system, with springs applied to the surface itself.

Tangent constraints are linear in the control points only while the weights
are frozen (s_u = J_u p with the weights fixed): they need ``weights="frozen"``.
"""

import numpy as np

from .. import solver
from ._cross_section_errors import GeneratorError
from ._generator_curve import generator_arrays

DEFAULT_TENSION = 1.0
DEFAULT_RIGIDITY = 0.1
AXES = "xyz"


def default_material():
    """Mass and damping 1, tension 1, rigidity 0.1 (per unit parameter length)."""
    return solver.Material(mass=1.0, damping=1.0, tension=DEFAULT_TENSION, rigidity=DEFAULT_RIGIDITY)


class Generator:
    """A D-NURBS generator curve with its springs and constraints.

    Parameters
    ----------
    source : Part.Edge, Part.Wire, list of Part.Edge, Part curve, or dn.solver.Curve
        The drawn curve (its rest shape). A chain of edges is joined exactly.
    name : str
        Used in messages: "profile", "trajectory Sketch001.Edge2", ...
    closed : bool or None
        None: closed (periodic) when its ends meet; True: it must be closed.
    material : dn.solver.Material, optional
        Scalars tension α and rigidity β; default ``default_material()``.
    """

    def __init__(self, source, name="generator", closed=None, material=None):
        self.name = name
        if isinstance(source, solver.Curve):
            self.curve = source.copy()
            if closed and not source.periodic:
                raise GeneratorError("%s is open; a closed (periodic) curve is needed here" % name)
        else:
            a = generator_arrays(source, name, closed)
            self.curve = solver.Curve(a["poles"], a["weights"], a["knots"], a["degree"], a["periodic"])
        if material is not None and not isinstance(material, solver.Material):
            raise GeneratorError("%s: material must be a dn.solver.Material" % name)
        self.material = material if material is not None else default_material()
        self.springs = []      # (u, target (3,), stiffness)
        self.fixed = []        # control point indices
        self.points = []       # (u, target (3,))
        self.tangents = []     # (u, direction (3,))
        self.coordinates = []  # (axis 0..2, value): every control point keeps it

    # --- description -----------------------------------------------------------------
    @property
    def closed(self):
        return bool(self.curve.periodic)

    @property
    def size(self):
        """Diagonal of the control polygon's bounding box (mm), at least 1e-9."""
        poles = self.curve.poles
        return max(float(np.linalg.norm(poles.max(axis=0) - poles.min(axis=0))), 1e-9)

    @property
    def has_forces(self):
        return bool(self.springs)

    @property
    def has_constraints(self):
        return bool(self.fixed or self.points or self.tangents or self.coordinates)

    def __repr__(self):
        return "Generator(%r, %d control points, degree %d, %s)" % (
            self.name, self.curve.ncp, self.curve.degree, "closed" if self.closed else "open")

    # --- building ----------------------------------------------------------------
    def _parameter(self, u, what):
        try:
            u = float(u)
        except (TypeError, ValueError):
            raise GeneratorError("%s: %s parameter must be a number, got %r" % (self.name, what, u)) from None
        if self.closed:
            return u - np.floor(u)  # one period is [0, 1)
        if not 0.0 <= u <= 1.0:
            raise GeneratorError("%s: %s at u = %g lies outside the curve (u runs from 0 to 1)"
                                 % (self.name, what, u))
        return u

    def _vector(self, value, what):
        try:
            v = np.array([float(value[0]), float(value[1]), float(value[2])])
        except (TypeError, ValueError, IndexError):
            raise GeneratorError("%s: %s must be a 3D point or vector, got %r" % (self.name, what, value)) from None
        if not np.all(np.isfinite(v)):
            raise GeneratorError("%s: %s must be finite" % (self.name, what))
        return v

    def add_spring(self, u, target, stiffness):
        """A Hookean spring (eq. 19) from the material point at u to ``target``."""
        u = self._parameter(u, "spring")
        k = float(stiffness)
        if not k > 0:
            raise GeneratorError("%s: spring stiffness must be > 0, got %g" % (self.name, k))
        self.springs.append((u, self._vector(target, "spring target"), k))
        return self

    def fix(self, indices):
        """Hold these control points (0-based indices) where they are."""
        n = self.curve.ncp
        for i in np.atleast_1d(indices):
            i = int(i)
            if not 0 <= i < n:
                raise GeneratorError("%s: control point %d does not exist (it has %d, numbered 0 to %d)"
                                     % (self.name, i, n, n - 1))
            if i not in self.fixed:
                self.fixed.append(i)
        return self

    def fix_ends(self):
        """Hold both ends of an open curve (its first and last control points)."""
        if self.closed:
            raise GeneratorError("%s is closed: it has no ends to fix" % self.name)
        return self.fix([0, self.curve.ncp - 1])

    def hold_point(self, u, target=None):
        """The material point at u must stay at ``target`` (default: where it is)."""
        u = self._parameter(u, "held point")
        target = self.curve.evaluate(u) if target is None else self._vector(target, "held point")
        self.points.append((u, target))
        return self

    def hold_tangent(self, u, direction=None):
        """The tangent at u must stay parallel to ``direction`` (default: as drawn)."""
        u = self._parameter(u, "held tangent")
        d = self.curve.derivatives(u, order=1)[1] if direction is None else self._vector(direction, "tangent")
        length = float(np.linalg.norm(d))
        if length == 0:
            raise GeneratorError("%s: the tangent at u = %g has no direction" % (self.name, u))
        self.tangents.append((u, d / length))
        return self

    def keep_coordinate(self, axis, value=0.0):
        """Every control point keeps coordinate ``axis`` ("x", "y" or "z") at ``value``."""
        if axis not in AXES:
            raise GeneratorError("%s: axis must be 'x', 'y' or 'z', got %r" % (self.name, axis))
        self.coordinates.append((AXES.index(axis), float(value)))
        return self

    # --- into the solver -------------------------------------------------------------
    def add_constraints(self, constraints, model, weights="frozen"):
        """Add this generator's constraints to ``constraints`` (a dn.solver.Constraints
        over several models) for the model with index ``model``."""
        for i in self.fixed:
            constraints.fix([i], model=model)
        for axis, value in self.coordinates:
            for i in range(self.curve.ncp):
                constraints.fix_coordinates(i, AXES[axis], values=[value], model=model)
        for u, target in self.points:
            constraints.point(u, target, model=model)
        if self.tangents and weights != "frozen":
            raise GeneratorError("%s: tangent constraints need frozen weights (they are linear "
                                 "only then)" % self.name)
        for u, direction in self.tangents:
            constraints.linear(*self._tangent_rows(constraints, model, u, direction),
                               label="%s: tangent at u=%g" % (self.name, u))

    def _tangent_rows(self, constraints, model, u, direction):
        """s_u(u) x d = 0 as two rows e_k . s_u = 0 (e_1, e_2 span the normal plane of d)."""
        e = _normal_plane(direction)
        Ju = self.curve.jacobian(u, term=1)  # (3, 4n): d s_u / d p
        rows = np.zeros((2, constraints.ndof))
        start = constraints.dof(0, 0, model=model)
        for k in range(2):
            r = e[k] @ Ju
            r[3::4] = 0.0  # weights are frozen: only the positions enter
            rows[k, start:start + Ju.shape[1]] = r
        return rows, np.zeros(2)

    def spring_gaps(self, curve=None):
        """Distance (mm) from each spring's material point to its target."""
        curve = self.curve if curve is None else curve
        return [float(np.linalg.norm(curve.evaluate(u) - t)) for u, t, _ in self.springs]


def _normal_plane(d):
    """Two unit vectors orthogonal to the unit vector d and to each other."""
    helper = np.eye(3)[int(np.argmin(np.abs(d)))]
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(d, e1)


def as_generator(source, name, closed=None):
    """``source`` if it is a Generator (checked for ``closed``), else a new Generator."""
    if isinstance(source, Generator):
        if closed and not source.closed:
            raise GeneratorError("%s is open; a closed curve is needed here" % source.name)
        return source
    return Generator(source, name=name, closed=closed)


def moved(generator, rotation, translation):
    """A copy of ``generator`` moved rigidly: x -> rotation @ x + translation
    (curve, spring targets, held points and tangents)."""
    R = np.asarray(rotation, dtype=float)
    t = np.asarray(translation, dtype=float)
    identity = np.allclose(R, np.eye(3), rtol=0, atol=1e-15) and not np.any(t)
    if generator.coordinates and not identity:
        raise GeneratorError("%s: coordinates kept by keep_coordinate() are world coordinates; "
                             "they cannot follow a change of frame" % generator.name)
    out = Generator.__new__(Generator)
    out.name = generator.name
    out.material = generator.material
    out.curve = generator.curve.copy()
    p = out.curve.p.reshape(-1, 4)
    p[:, :3] = p[:, :3] @ R.T + t
    out.curve.p = p.ravel()
    out.springs = [(u, R @ d + t, k) for u, d, k in generator.springs]
    out.fixed = list(generator.fixed)
    out.points = [(u, R @ d + t) for u, d in generator.points]
    out.tangents = [(u, R @ d) for u, d in generator.tangents]
    out.coordinates = list(generator.coordinates)
    return out
