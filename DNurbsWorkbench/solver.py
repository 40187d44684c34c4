# SPDX-License-Identifier: GPL-3.0-or-later
"""Python facade of the compiled D-NURBS core (``_dnurbs``).

Shapes at this boundary (see docs/architecture.md):

* ``p``: flat float array ``[x, y, z, w]`` per control point, control points
  row-major (last parameter's index fastest), as in the paper (§4.2).
* Curve poles ``(n, 3)``, weights ``(n,)``; surface poles ``(nu, nv, 3)``,
  weights ``(nu, nv)``; volume poles ``(nu, nv, nw, 3)``, weights ``(nu, nv, nw)``.
* Knots: the full non-decreasing vector (``n + degree + 1`` values) for open
  directions; for periodic ones the ``n + 1`` flat knots of one period
  ``t[0..n]`` with ``t[n] = t[0] + T`` (span ``[t0, t1]`` uses poles
  ``0..degree``, OpenCASCADE's numbering).

Every function raises ``ValueError`` with a message naming the bad argument.
If the compiled module is missing or stale, using anything here raises
:class:`SolverNotBuilt` ("DNurbs solver not built: run make").
"""

import numbers

import numpy as np

ABI_VERSION = 1
_core_module = None


class SolverNotBuilt(ImportError):
    """The compiled module is missing or does not match this package."""


def _core():
    global _core_module
    if _core_module is None:
        try:
            from . import _dnurbs
        except ImportError as exc:
            raise SolverNotBuilt("DNurbs solver not built: run make (%s)" % exc) from None
        if getattr(_dnurbs, "ABI_VERSION", None) != ABI_VERSION:
            raise SolverNotBuilt("DNurbs solver not built: run make (the compiled module is stale)")
        _core_module = _dnurbs
    return _core_module


def available():
    """True if the compiled core can be imported."""
    try:
        _core()
        return True
    except SolverNotBuilt:
        return False


# ---------------------------------------------------------------- helpers

def _array(value, name, shape_tail=None, ndim=None):
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("%s: expected an array of numbers" % name) from None
    if ndim is not None and a.ndim != ndim:
        raise ValueError("%s: expected a %d-dimensional array, got shape %s" % (name, ndim, a.shape))
    if shape_tail is not None and a.shape[-len(shape_tail):] != tuple(shape_tail):
        raise ValueError("%s: expected shape (..., %s), got %s"
                         % (name, ", ".join(map(str, shape_tail)), a.shape))
    if not np.all(np.isfinite(a)):
        raise ValueError("%s: contains NaN or infinite values" % name)
    return a


def _vector3(value, name):
    return _array(value, name, ndim=1, shape_tail=(3,))


def _knots(value, name):
    k = _array(value, name, ndim=1)
    return [float(x) for x in k]


def _int(value, name, low=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError("%s: expected an integer, got %r" % (name, value))
    if low is not None and value < low:
        raise ValueError("%s: must be at least %d" % (name, low))
    return int(value)


def _scalar(value, name, low=None):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError("%s: expected a number, got %r" % (name, value)) from None
    if not np.isfinite(x):
        raise ValueError("%s: must be finite" % name)
    if low is not None and x < low:
        raise ValueError("%s: must be >= %g, got %g" % (name, low, x))
    return x


# ---------------------------------------------------------------- models

class _Model:
    """Common part of curves, surfaces and volumes (a tensor-product NURBS)."""

    dim = 0
    _names = ("u", "v", "w")

    def _build(self, poles, weights, knots, degrees, periodic):
        poles = _array(poles, "poles", shape_tail=(3,), ndim=self.dim + 1)
        counts = poles.shape[:-1]
        weights = _array(weights, "weights")
        if weights.shape != counts:
            raise ValueError("weights: expected shape %s to match the poles, got %s" % (counts, weights.shape))
        if np.any(weights <= 0):
            raise ValueError("weights: every weight must be positive (smallest is %g)" % weights.min())
        p = np.concatenate([poles.reshape(-1, 3), weights.reshape(-1, 1)], axis=1).ravel()
        degrees = [_int(d, "degree", 1) for d in degrees]
        self._m = _core().Model([_knots(k, "knots" if self.dim == 1 else "knots_" + self._names[i])
                                 for i, k in enumerate(knots)],
                                degrees, list(counts), [bool(x) for x in periodic], p)

    @classmethod
    def _wrap(cls, core_model):
        obj = cls.__new__(cls)
        obj._m = core_model
        return obj

    # generalized coordinates
    @property
    def p(self):
        """Flat generalized coordinates ``[x, y, z, w]`` per control point."""
        return np.array(self._m.p)

    @p.setter
    def p(self, value):
        self._m.p = _array(value, "p", ndim=1)

    @property
    def counts(self):
        return tuple(self._m.count(d) for d in range(self.dim))

    @property
    def ncp(self):
        return self._m.ncp

    @property
    def poles(self):
        return self.p.reshape(-1, 4)[:, :3].reshape(self.counts + (3,))

    @property
    def weights(self):
        return self.p.reshape(-1, 4)[:, 3].reshape(self.counts)

    def _params(self, params):
        if len(params) != self.dim:
            raise ValueError("expected %d parameter(s), got %d" % (self.dim, len(params)))
        return [_scalar(x, "parameter " + self._names[i]) for i, x in enumerate(params)]

    def evaluate(self, *params):
        """Point s(params) as a (3,) array."""
        return np.array(self._m.evaluate(self._params(params), 0)[0])

    def derivatives(self, *params, order=2):
        """Value and parametric derivatives up to `order`: (nterms, 3).

        Rows: value; first derivatives (u, v, w); second derivatives in the
        order uu, uv, uw, vv, vw, ww restricted to the model's parameters.
        """
        return np.array(self._m.evaluate(self._params(params), int(order)))

    def jacobian(self, *params, term=0):
        """Dense (3, N) Jacobian J (eqs. 4-9), or of a parametric derivative term."""
        return np.array(self._m.jacobian(self._params(params), int(term)))

    def domain(self, d=0):
        return tuple(self._m.domain(d))

    def spans(self, d=0):
        """Non-empty knot spans (one finite element each) along parameter d."""
        return [tuple(s) for s in self._m.spans(d)]

    def copy(self):
        return type(self)._wrap(_core().Model([self._m.knots(d) for d in range(self.dim)],
                                              [self._m.degree(d) for d in range(self.dim)],
                                              list(self.counts),
                                              [self._m.periodic(d) for d in range(self.dim)],
                                              self._m.p))


class Curve(_Model):
    """D-NURBS curve: poles (n, 3), weights (n,), knots, degree 1..5."""

    dim = 1

    def __init__(self, poles, weights, knots, degree, periodic=False):
        self._build(poles, weights, [knots], [degree], [periodic])

    @property
    def degree(self):
        return self._m.degree(0)

    @property
    def knots(self):
        return np.array(self._m.knots(0))

    @property
    def periodic(self):
        return self._m.periodic(0)

    @classmethod
    def from_part(cls, geom):
        """Exact conversion from a Part curve or edge (non-BSpline via toNurbs)."""
        from . import convert
        a = convert.curve_arrays(geom)
        return cls(a["poles"], a["weights"], a["knots"], a["degree"], a["periodic"])

    def to_part(self):
        """The exact Part.BSplineCurve."""
        from . import convert
        return convert.make_bspline_curve(self.poles, self.weights, self.knots, self.degree, self.periodic)


class Surface(_Model):
    """D-NURBS surface: poles (nu, nv, 3), weights (nu, nv)."""

    dim = 2

    def __init__(self, poles, weights, knots_u, knots_v, degree_u, degree_v, periodic_u=False, periodic_v=False):
        self._build(poles, weights, [knots_u, knots_v], [degree_u, degree_v], [periodic_u, periodic_v])

    degree_u = property(lambda self: self._m.degree(0))
    degree_v = property(lambda self: self._m.degree(1))
    knots_u = property(lambda self: np.array(self._m.knots(0)))
    knots_v = property(lambda self: np.array(self._m.knots(1)))
    periodic_u = property(lambda self: self._m.periodic(0))
    periodic_v = property(lambda self: self._m.periodic(1))

    def normal(self, u, v):
        """Unit normal s_u x s_v / |s_u x s_v| at (u, v)."""
        d = self.derivatives(u, v, order=1)
        n = np.cross(d[1], d[2])
        length = np.linalg.norm(n)
        if length == 0:
            raise ValueError("normal: the surface is degenerate at (%g, %g)" % (u, v))
        return n / length

    @classmethod
    def from_part(cls, geom):
        """Exact conversion from a Part surface or face (non-BSpline via toNurbs)."""
        from . import convert
        a = convert.surface_arrays(geom)
        return cls(a["poles"], a["weights"], a["knots_u"], a["knots_v"], a["degree_u"], a["degree_v"],
                   a["periodic_u"], a["periodic_v"])

    def to_part(self):
        """The exact Part.BSplineSurface."""
        from . import convert
        return convert.make_bspline_surface(self.poles, self.weights, self.knots_u, self.knots_v,
                                            self.degree_u, self.degree_v, self.periodic_u, self.periodic_v)


class Volume(_Model):
    """D-NURBS volume (trivariate): poles (nu, nv, nw, 3), weights (nu, nv, nw)."""

    dim = 3

    def __init__(self, poles, weights, knots_u, knots_v, knots_w, degree_u, degree_v, degree_w):
        self._build(poles, weights, [knots_u, knots_v, knots_w], [degree_u, degree_v, degree_w],
                    [False, False, False])

    degrees = property(lambda self: tuple(self._m.degree(d) for d in range(3)))
    knots = property(lambda self: tuple(np.array(self._m.knots(d)) for d in range(3)))


_TYPES = {1: Curve, 2: Surface, 3: Volume}


def _as_models(model):
    models = list(model) if isinstance(model, (list, tuple)) else [model]
    for m in models:
        if not isinstance(m, _Model):
            raise ValueError("model: expected a dn.solver Curve, Surface or Volume, got %r" % type(m).__name__)
    return models


# ---------------------------------------------------------------- material

class Material:
    """Uniform densities of eq. (15): mass μ, damping γ, tension α, rigidity β.

    For a curve ``tension`` = α and ``rigidity`` = β (scalars); for a surface
    ``tension`` = (α11, α22) and ``rigidity`` = (β11, β12, β22); for a volume
    3 tensions and 6 rigidities (uu, uv, uw, vv, vw, ww). A scalar sets every
    component.
    """

    def __init__(self, mass=1.0, damping=1.0, tension=1.0, rigidity=1.0):
        self.mass = _scalar(mass, "mass", 0.0)
        self.damping = _scalar(damping, "damping", 0.0)
        self.tension = self._components(tension, "tension")
        self.rigidity = self._components(rigidity, "rigidity")

    @staticmethod
    def _components(value, name):
        if np.isscalar(value):
            return _scalar(value, name, 0.0)
        vals = tuple(_scalar(x, name, 0.0) for x in value)
        if not vals:
            raise ValueError("%s: empty" % name)
        return vals

    def _expand(self, value, count, name):
        if isinstance(value, float):
            return [value] * count
        if len(value) != count:
            raise ValueError("%s: expected %d value(s) for this model, got %d" % (name, count, len(value)))
        return list(value)

    def _core(self, dim):
        return _core().Material(self.mass, self.damping,
                                self._expand(self.tension, dim, "tension"),
                                self._expand(self.rigidity, dim * (dim + 1) // 2, "rigidity"))

    def __repr__(self):
        return "Material(mass=%r, damping=%r, tension=%r, rigidity=%r)" % (
            self.mass, self.damping, self.tension, self.rigidity)


def _as_materials(material, models):
    if material is None:
        material = Material()
    mats = list(material) if isinstance(material, (list, tuple)) else [material] * len(models)
    if len(mats) != len(models):
        raise ValueError("material: one material per model expected")
    for m in mats:
        if not isinstance(m, Material):
            raise ValueError("material: expected a dn.solver.Material")
    return [mat._core(m.dim) for mat, m in zip(mats, models)]


def _quadrature(quadrature, models):
    if quadrature is None:
        return []
    q = list(quadrature) if not np.isscalar(quadrature) else [quadrature]
    return [[_int(q[d] if len(q) > 1 else q[0], "quadrature", 1) for d in range(m.dim)] for m in models]


# ---------------------------------------------------------------- matrices

def matrices(model, material=None, weights="dynamic", quadrature=None):
    """Assembled (M, D, K) of eqs. (12), (14), (16) as scipy.sparse (N, N).

    With ``weights="frozen"`` the weight rows and columns are zero (weights
    are not degrees of freedom then).
    """
    import scipy.sparse as sp
    models = _as_models(model)
    frozen = _weights_mode(weights)
    M, D, K = _core().matrices([m._m for m in models], _as_materials(material, models), frozen,
                               _quadrature(quadrature, models))
    return sp.csc_matrix(M), sp.csc_matrix(D), sp.csc_matrix(K)


def _weights_mode(weights):
    if weights not in ("dynamic", "frozen"):
        raise ValueError("weights: must be 'dynamic' or 'frozen', got %r" % (weights,))
    return weights == "frozen"


# ---------------------------------------------------------------- constraints

class Constraints:
    """Geometric constraints on one model (or several, for multi-patch systems).

    Indices of control points are flat row-major indices within a model;
    ``model=k`` selects the k-th model of a multi-patch set.
    """

    def __init__(self, model):
        self.models = _as_models(model)
        self._c = _core().Constraints()
        self._offsets = np.cumsum([0] + [4 * m.ncp for m in self.models])
        self.ndof = int(self._offsets[-1])

    # -- helpers
    def _model_index(self, model):
        k = _int(model, "model", 0)
        if k >= len(self.models):
            raise ValueError("model: index %d out of range (%d models)" % (k, len(self.models)))
        return k

    def dof(self, index, coord, model=0):
        """Global index of coordinate `coord` (0..3 = x, y, z, w) of control point `index`."""
        k = self._model_index(model)
        n = self.models[k].ncp
        if not 0 <= index < n:
            raise ValueError("control point index %d out of range (model has %d)" % (index, n))
        return int(self._offsets[k] + 4 * index + coord)

    def _rows(self, entries_list, b_list, label):
        lab = self._c.add_label(label)
        row, col, val = [], [], []
        for i, entries in enumerate(entries_list):
            for c, v in entries:
                row.append(i)
                col.append(c)
                val.append(v)
        self._c.add_rows(np.array(row, dtype=np.int32), np.array(col, dtype=np.int32), np.array(val, float),
                         np.array(b_list, float), np.full(len(b_list), lab, dtype=np.int32))

    # -- builder
    def fix(self, indices, model=0):
        """Keep these control points (positions) where they are now."""
        k = self._model_index(model)
        p = self.models[k].p
        for i in np.atleast_1d(indices):
            i = _int(int(i), "index", 0)
            self.fix_coordinates(i, "xyz", model=k, _p=p)
        return self

    def fix_coordinates(self, index, coords="xyz", values=None, model=0, _p=None):
        """Hold single coordinates ('x', 'y', 'z', 'w') of one control point."""
        k = self._model_index(model)
        p = self.models[k].p if _p is None else _p
        for j, ch in enumerate(coords):
            if ch not in "xyzw":
                raise ValueError("coords: use letters from 'xyzw', got %r" % coords)
            c = "xyzw".index(ch)
            g = self.dof(index, c, k)
            value = p[4 * index + c] if values is None else _scalar(np.atleast_1d(values)[j], "values")
            self._rows([[(g, 1.0)]], [-value], "fix %s of control point %d%s" % (ch, index, self._in(k)))
        return self

    def fix_weights(self):
        """Freeze every weight: point and normal constraints become linear."""
        self._c.weights_fixed = True
        return self

    def point(self, *args, model=0):
        """``point(u, target)`` (curve) or ``point(u, v, target)``: s(u, v) = target."""
        k = self._model_index(model)
        m = self.models[k]
        params, target = args[:-1], _vector3(args[-1], "target")
        params = m._params(params)
        self._check_domain(m, params, "point constraint")
        lab = self._c.add_label("point(%s) = (%g, %g, %g)%s" % (
            ", ".join("%s=%g" % (m._names[i], x) for i, x in enumerate(params)), *target, self._in(k)))
        self._c.add_geometric("point", k, params, target, lab)
        return self

    def normal(self, u, v, normal, model=0):
        """The surface normal at (u, v) must be parallel to `normal`."""
        k = self._model_index(model)
        m = self.models[k]
        if m.dim != 2:
            raise ValueError("normal constraint: only surfaces have normals")
        n = _vector3(normal, "normal")
        if np.linalg.norm(n) == 0:
            raise ValueError("normal constraint: the normal must not be zero")
        params = m._params((u, v))
        self._check_domain(m, params, "normal constraint")
        lab = self._c.add_label("normal(u=%g, v=%g) || (%g, %g, %g)%s" % (params[0], params[1], *n, self._in(k)))
        self._c.add_geometric("normal", k, params, n, lab)
        return self

    def linear(self, A, b, label="linear constraint"):
        """Any A p + b = 0 over the concatenated coordinates; A (k, N) dense or scipy.sparse."""
        import scipy.sparse as sp
        A = sp.coo_matrix(A)
        b = _array(b, "b").ravel()
        if A.shape[1] != self.ndof:
            raise ValueError("linear: A must have %d columns (len(p)), got %d" % (self.ndof, A.shape[1]))
        if A.shape[0] != b.size:
            raise ValueError("linear: A has %d rows but b has %d values" % (A.shape[0], b.size))
        if not np.all(np.isfinite(A.data)):
            raise ValueError("linear: A contains NaN or infinite values")
        lab = self._c.add_label(label)
        self._c.add_rows(A.row.astype(np.int32), A.col.astype(np.int32), A.data.astype(float), b,
                         np.full(b.size, lab, dtype=np.int32))
        return self

    def reduce(self, least_squares=False, weights=None):
        """``G, q0`` with p = G q + q0 (eq. 21); ``G`` scipy.sparse (N, M).

        Point and normal constraints are included while the weights are frozen
        (``fix_weights()`` or ``weights="frozen"``); otherwise they are
        nonlinear and left to the simulation (eqs. 25-27). Details of the last
        reduction (redundant count, residual) are in ``self.info``.
        """
        import scipy.sparse as sp
        frozen = False if weights is None else _weights_mode(weights)
        r = _core().reduce([m._m for m in self.models], [Material()._core(m.dim) for m in self.models],
                           self._c, frozen, bool(least_squares))
        self.info = {k: r[k] for k in ("redundant", "residual", "violated", "nonlinear", "free")}
        return sp.csc_matrix(r["G"]), np.array(r["q0"])

    # -- misc
    def _in(self, k):
        return "" if len(self.models) == 1 else " of model %d" % k

    @staticmethod
    def _check_domain(m, params, what):
        for d, x in enumerate(params):
            if m._m.periodic(d):
                continue
            a, b = m.domain(d)
            if not (a - 1e-12 * (b - a) <= x <= b + 1e-12 * (b - a)):
                raise ValueError("%s: parameter %s = %g lies outside the domain [%g, %g]"
                                 % (what, m._names[d], x, a, b))


# ---------------------------------------------------------------- simulation

class Simulation:
    """Dynamics of constrained D-NURBS (§6.3-6.4).

    ``scheme``: "implicit" (eq. 29/31), "explicit" (eq. 47/48) or
    "first_order" (eq. 34/35); ``weights``: "dynamic" or "frozen".
    Options: ``quadrature`` (Gauss points per direction, default degree+2),
    ``threads`` (default 1), ``least_squares`` (meet inconsistent linear
    constraints in the least-squares sense), ``extrapolate`` (eq. 30, default
    True), ``cg_iterations`` (10) and ``cg_tolerance`` (1e-3).
    """

    def __init__(self, model, material=None, constraints=None, dt=0.01, scheme="implicit", weights="dynamic",
                 quadrature=None, threads=1, least_squares=False, extrapolate=True, cg_iterations=10,
                 cg_tolerance=1e-3):
        self._models_in = _as_models(model)
        self._single = not isinstance(model, (list, tuple))
        frozen = _weights_mode(weights)
        if constraints is None:
            constraints = Constraints(self._models_in)
        if not isinstance(constraints, Constraints):
            raise ValueError("constraints: expected a dn.solver.Constraints")
        if len(constraints.models) != len(self._models_in):
            raise ValueError("constraints: built for %d model(s), simulation has %d"
                             % (len(constraints.models), len(self._models_in)))
        if scheme not in ("implicit", "explicit", "first_order"):
            raise ValueError("scheme: must be 'implicit', 'explicit' or 'first_order', got %r" % (scheme,))
        self.constraints = constraints
        self.weights = weights
        self.scheme = scheme
        self._sim = _core().Simulation([m._m for m in self._models_in], _as_materials(material, self._models_in),
                                       constraints._c, _scalar(dt, "dt"), scheme, frozen, bool(least_squares),
                                       _quadrature(quadrature, self._models_in), _int(threads, "threads", 1))
        self._sim.extrapolate = bool(extrapolate)
        self._sim.set_cg(_int(cg_iterations, "cg_iterations", 1), _scalar(cg_tolerance, "cg_tolerance"))
        self._force = np.zeros(3)

    # -- state
    @property
    def p(self):
        return np.array(self._sim.p)

    @p.setter
    def p(self, value):
        self._sim.p = _array(value, "p", ndim=1)

    @property
    def model(self):
        """The current geometry, same type as the input (a list for multi-patch input)."""
        ms = self.models
        return ms[0] if self._single else ms

    @property
    def models(self):
        return [type(m)._wrap(self._sim.model(k)) for k, m in enumerate(self._models_in)]

    @property
    def reduction(self):
        """dict: G, q0, free, redundant, residual, nonlinear."""
        return self._sim.reduction

    dt = property(lambda self: self._sim.dt, lambda self, v: setattr(self._sim, "dt", _scalar(v, "dt")))
    threads = property(lambda self: self._sim.threads,
                       lambda self, v: setattr(self._sim, "threads", _int(v, "threads", 1)))

    def set_material(self, material, model=0):
        """Change a model's densities while simulating (restarts from rest)."""
        if not isinstance(material, Material):
            raise ValueError("material: expected a dn.solver.Material")
        m = self._models_in[model]
        self._sim.set_material(model, material._core(m.dim))

    def set_baumgarte(self, a, b=None):
        """Stabilization factors of C'' + 2a C' + b² C = 0 (default b = a: critical)."""
        self._sim.set_baumgarte(_scalar(a, "a", 0.0), -1.0 if b is None else _scalar(b, "b"))

    def constraint_values(self):
        """C(p) of the nonlinear constraints (empty if none)."""
        return np.array(self._sim.constraint_values())

    # -- forces
    def add_spring(self, *args, model=0):
        """``add_spring(u, target, stiffness, spread=0.0)`` (curve) or
        ``add_spring(u, v, target, stiffness, spread=0.0)`` (surface): a Hookean
        spring from material point (u, v) to `target` (eq. 19). Returns a handle."""
        m = self._models_in[model]
        d = m.dim
        if len(args) not in (d + 2, d + 3):
            raise ValueError("add_spring: expected %d parameters, target, stiffness[, spread]" % d)
        params = m._params(args[:d])
        Constraints._check_domain(m, params, "spring")
        target = _vector3(args[d], "target")
        k = _scalar(args[d + 1], "stiffness", 0.0)
        spread = _scalar(args[d + 2], "spread", 0.0) if len(args) == d + 3 else 0.0
        return self._sim.add_spring(model, params, target, k, spread)

    def move_spring(self, h, target=None, u=None, v=None, w=None):
        """Move a spring's target and/or its material point while simulating."""
        patch, params, _t, _k, _s = self._sim.spring(h)
        new = list(params)
        for i, x in enumerate((u, v, w)[:len(params)]):
            if x is not None:
                new[i] = _scalar(x, "uvw"[i])
        changed = any(x is not None for x in (u, v, w))
        if changed:
            Constraints._check_domain(self._models_in[patch], new, "spring")
        self._sim.move_spring(h, None if target is None else _vector3(target, "target"),
                              new if changed else None)

    def remove_spring(self, h):
        self._sim.remove_spring(h)

    def spring(self, h):
        """(model, params, target, stiffness, spread) of a spring."""
        return self._sim.spring(h)

    def add_force(self, f):
        """Add a constant force density f (3,) over the domain: f_p = ∫ Jᵀ f (eq. 18)."""
        self._force = self._force + _vector3(f, "force")
        self._sim.set_force(self._force)

    def set_force(self, f):
        """Replace the constant force density."""
        self._force = _vector3(f, "force")
        self._sim.set_force(self._force)

    def set_pressure(self, pressure):
        """Pressure along the normal: force density P (s_u x s_v) (surfaces)."""
        self._sim.set_pressure(_scalar(pressure, "pressure"))

    # -- time
    def step(self, n=1):
        """Advance n steps; dict with steps, cg_iterations, residual, drift, ..."""
        return self._sim.step(_int(n, "n", 0))

    def relax(self, tol=1e-9, max_steps=100000):
        """Run to static equilibrium; dict with steps, converged, residual."""
        return self._sim.relax(_scalar(tol, "tol"), _int(max_steps, "max_steps", 1))

    def energy(self):
        """dict with kinetic, potential (eq. 15), springs, weight_penalty, total."""
        return self._sim.energy()

    def matrix(self, which):
        """Assembled 'M', 'D' or 'K' at the current state (scipy.sparse)."""
        import scipy.sparse as sp
        return sp.csc_matrix(self._sim.matrix(which))
