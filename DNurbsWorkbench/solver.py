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
import os

import numpy as np

ABI_VERSION = 4
_core_module = None


class SolverNotBuilt(ImportError):
    """The compiled module is missing or does not match this package."""


def _core():
    global _core_module
    if _core_module is None:
        # OpenMP threads that spin while they wait steal the core from
        # FreeCAD (and from each other on a busy machine): wait passively.
        # libgomp reads this when it is first loaded, i.e. with the module.
        os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
        try:
            from . import _dnurbs
        except ImportError as exc:
            raise SolverNotBuilt("DNurbs solver not built: run make (%s)" % exc) from None
        if getattr(_dnurbs, "ABI_VERSION", None) != ABI_VERSION:
            raise SolverNotBuilt("DNurbs solver not built: run make (the compiled module is stale)")
        _core_module = _dnurbs
    return _core_module


def require_built():
    """Raise SolverNotBuilt (saying whether the module is missing or stale) unless the core loads."""
    _core()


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


def _brief(idx, most=8):
    idx = [int(i) for i in idx]
    return ", ".join(map(str, idx[:most])) + (" ... (%d in all)" % len(idx) if len(idx) > most else "")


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

    def project(self, point, start=None, iterations=50):
        """(u, v) of the surface point nearest ``point`` (3,): Newton's method
        on the squared distance from ``start`` (u, v) or from the nearest of a
        15 x 15 parameter grid. Periodic directions wrap; open ones stop at
        their ends. A local minimum: for a far point on a folded surface give
        a start near the answer."""
        point = _vector3(point, "point")
        return _project_to_surface(self, point, iterations, start)

    @classmethod
    def from_part(cls, geom):
        """Exact conversion from a Part surface or face (non-BSpline via toNurbs)."""
        from . import convert
        a = convert.surface_arrays(geom, loops=False)  # trimming loops are not part of the model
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
        m = self.models[k]
        idx = np.atleast_1d(np.asarray(indices))
        if idx.size == 0:
            return self
        if idx.dtype.kind not in "iu" or idx.ndim != 1:
            raise ValueError("indices: expected integer control point indices")
        if idx.min() < 0 or idx.max() >= m.ncp:
            raise ValueError("indices: control point index out of range (model has %d)" % m.ncp)
        # One row per coordinate, all in one block: p[dof] - value = 0.
        P = m.p.reshape(-1, 4)
        dofs = (self._offsets[k] + 4 * idx[:, None] + np.arange(3)[None, :]).ravel()
        values = P[idx, :3].ravel()
        lab = self._c.add_label("fix control points %s%s" % (_brief(idx), self._in(k)))
        n = dofs.size
        self._c.add_rows(np.arange(n, dtype=np.int32), dofs.astype(np.int32), np.ones(n), -values,
                         np.full(n, lab, dtype=np.int32))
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

    # -- boundaries, continuity, seams (surfaces; rows of _constraint_rows)
    def _hold_weights(self, cps):
        """Hold the weights of (model, control point) pairs at their values."""
        cps = sorted(set(cps))
        if not cps:
            return
        dofs = np.array([self.dof(c, 3, k) for k, c in cps], dtype=np.int32)
        vals = np.array([self.models[k].p[4 * c + 3] for k, c in cps])
        lab = self._c.add_label("weights held by a boundary constraint")
        n = dofs.size
        self._c.add_rows(np.arange(n, dtype=np.int32), dofs, np.ones(n), -vals, np.full(n, lab, dtype=np.int32))

    def _add(self, rows, b, label):
        if rows:
            self._rows(rows, b, label)

    def boundary_curve(self, side, curve, model=0):
        """The boundary `side` ("u0", "u1", "v0", "v1") of a surface equals `curve`
        (a dn.solver.Curve or a Part curve/edge), parameters matched linearly.

        Exact when the curve has the boundary's basis (degree, knots, weights
        up to scale): the boundary row of poles is fixed to the curve's poles.
        Otherwise the boundary passes through the curve at one sample per
        pole (Greville sites). The weights involved are held.
        """
        from . import _constraint_rows as cr
        k = self._model_index(model)
        m = self.models[k]
        cr.check_side(m, side)
        c = curve if isinstance(curve, Curve) else Curve.from_part(curve)
        d = cr.along(side)
        row = self._row_indices(m, side, 0)
        if self._same_basis(m, d, c, row):
            P = c.poles
            lab = "boundary %s = curve (exact)%s" % (side, self._in(k))
            rows, b = [], []
            for i, cp in enumerate(row):
                for x in range(3):
                    rows.append([(self.dof(cp, x, k), 1.0)])
                    b.append(-P[i, x])
            self._add(rows, b, lab)
            self._hold_weights((k, cp) for cp in row)
            return self
        (a0, a1), (c0, c1) = m.domain(d), c.domain()

        def target(i, t, value):
            return c.evaluate(c0 + (t - a0) / (a1 - a0) * (c1 - c0))
        rows, b, cps = cr.rows_of_point_function(m, self._offsets[k], side, 0, target)
        self._add(rows, b, "boundary %s through curve%s" % (side, self._in(k)))
        self._hold_weights((k, cp) for cp in cps)
        return self

    def _boundary_samples(self, side, model, samples):
        """(model index, model, parameter pairs) of the samples along `side`
        (Greville sites by default, else the given values along it)."""
        from . import _constraint_rows as cr
        k = self._model_index(model)
        m = self.models[k]
        cr.check_side(m, side)
        ts = cr.greville(m, cr.along(side)) if samples is None else np.asarray(samples, float)
        edge = cr.edge_value(m, side)
        return k, m, [cr.params_on(side, t, edge) for t in ts]

    def tangent(self, side, surface, model=0, samples=None):
        """G1 along `side`: the cross derivative lies in the tangent plane of
        `surface` (Part surface or face, or dn.solver.Surface) at each boundary
        sample (Greville sites by default). Use with the boundary on it."""
        from . import _constraint_rows as cr
        k, m, params = self._boundary_samples(side, model, samples)
        rows, b, cps = [], [], set()
        for prm in params:
            n, _ = _surface_frame(surface, m.evaluate(*prm))
            r, _v, cp = cr.derivative_rows(m, self._offsets[k], prm, cr.cross_term(side, 1))
            rows.append(cr.dotted_row(r, n))
            b.append(0.0)
            cps.update(cp)
        self._add(rows, b, "tangent (G1) along %s%s" % (side, self._in(k)))
        self._hold_weights((k, cp) for cp in cps)
        return self

    def curvature(self, side, surface, model=0, samples=None):
        """G2 along `side` (with G1 and the boundary on `surface`): the normal
        curvature across the boundary equals the surface's, n·s_cc = II(s_c, s_c)
        (Pegna-Wolter linkage theorem). Linear with the current cross
        derivative s_c: exact when the first two rows are held (or re-apply
        after relaxing)."""
        from . import _constraint_rows as cr
        k, m, params = self._boundary_samples(side, model, samples)
        rows, b, cps = [], [], set()
        for prm in params:
            n, second = _surface_frame(surface, m.evaluate(*prm))
            _r1, sc, _ = cr.derivative_rows(m, self._offsets[k], prm, cr.cross_term(side, 1))
            r2, _v2, cp = cr.derivative_rows(m, self._offsets[k], prm, cr.cross_term(side, 2))
            rows.append(cr.dotted_row(r2, n))
            b.append(-second(sc))
            cps.update(cp)
        self._add(rows, b, "curvature (G2) along %s%s" % (side, self._in(k)))
        self._hold_weights((k, cp) for cp in cps)
        return self

    def continuity(self, side, other_model, other_side, order=1, model=0, reverse=False):
        """C0/C1/C2 (order 0-2) between this model's `side` and another model's
        `other_side` (multi-patch systems): the cross derivatives up to `order`
        agree along the shared boundary, whose bases must match."""
        from . import _constraint_rows as cr
        ka, kb = self._model_index(model), self._model_index(other_model)
        ma, mb = self.models[ka], self.models[kb]
        cr.check_side(ma, side)
        cr.check_side(mb, other_side)
        if order not in (0, 1, 2):
            raise ValueError("order: continuity order must be 0, 1 or 2")
        for j in range(order + 1):
            rows, b, cps = cr.matching_rows(ma, self._offsets[ka], side, mb, self._offsets[kb], other_side, j,
                                            reverse)
            self._add(rows, b, "C%d between %s of model %d and %s of model %d" % (j, side, ka, other_side, kb))
            self._hold_weights(((ka if w == 0 else kb), c) for w, c in cps)
        return self

    def seam(self, direction="u", order=1, model=0):
        """Close a clamped surface on itself: C0..C`order` between the sides
        "<direction>0" and "<direction>1" (a periodic basis needs none)."""
        if direction not in ("u", "v"):
            raise ValueError("direction: 'u' or 'v'")
        return self.continuity(direction + "0", model, direction + "1", order=order, model=model)

    @staticmethod
    def _row_indices(m, side, k):
        nu, nv = m.counts
        if side == "u0":
            return [k * nv + j for j in range(nv)]
        if side == "u1":
            return [(nu - 1 - k) * nv + j for j in range(nv)]
        if side == "v0":
            return [i * nv + k for i in range(nu)]
        return [i * nv + (nv - 1 - k) for i in range(nu)]

    @staticmethod
    def _same_basis(m, d, c, row):
        if c.degree != m._m.degree(d) or c.ncp != len(row) or c.periodic != m._m.periodic(d):
            return False
        ta, tc = np.array(m._m.knots(d)), c.knots
        if ta.size != tc.size:
            return False
        na = (ta - ta[0]) / (ta[-1] - ta[0])
        nc = (tc - tc[0]) / (tc[-1] - tc[0])
        if np.abs(na - nc).max() > 1e-12:
            return False
        w_row = m.p.reshape(-1, 4)[row, 3]
        ratio = c.weights / w_row
        return np.abs(ratio - ratio[0]).max() <= 1e-12 * abs(ratio[0])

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


def _surface_frame(surface, point):
    """Unit normal n at the point of `surface` nearest `point`, and the
    second fundamental form as a function II(d) = n · (second derivative along
    the tangent vector d), d given in space (its tangential part is used).

    `surface`: a Part surface or face, or a dn.solver.Surface."""
    if isinstance(surface, Surface):
        u, v = _project_to_surface(surface, point)
        d = surface.derivatives(u, v, order=2)
        su, sv, suu, suv, svv = d[1], d[2], d[3], d[4], d[5]
    else:
        import FreeCAD
        geom = getattr(surface, "Surface", surface)
        u, v = geom.parameter(FreeCAD.Vector(*point))
        su, sv = (np.array(geom.getDN(u, v, 1, 0)), np.array(geom.getDN(u, v, 0, 1)))
        suu, suv, svv = (np.array(geom.getDN(u, v, 2, 0)), np.array(geom.getDN(u, v, 1, 1)),
                         np.array(geom.getDN(u, v, 0, 2)))
    n = np.cross(su, sv)
    n /= np.linalg.norm(n)
    L, M, N = suu @ n, suv @ n, svv @ n
    E = np.array([[su @ su, su @ sv], [su @ sv, sv @ sv]])

    def second(d):
        a, b = np.linalg.solve(E, [d @ su, d @ sv])
        return L * a * a + 2 * M * a * b + N * b * b
    return n, second


def _bounded_newton_step(x, g, H, doms, periodic, scale):
    """Newton step on the parameter box: a coordinate resting on an open end
    that the gradient pushes outward is held, the other minimized alone."""
    free = [d for d in (0, 1) if periodic[d] or not (
        (x[d] <= doms[d][0] and g[d] > 0) or (x[d] >= doms[d][1] and g[d] < 0))]
    step = np.zeros(2)
    if len(free) == 2 and H[0, 0] > 0 and np.linalg.det(H) > 0:
        return np.linalg.solve(H, -g)
    for d in free:
        # Alone, or away from a minimum's neighbourhood: 1-D Newton if
        # convex there, else a gradient step of the Gauss-Newton size.
        step[d] = -g[d] / (H[d, d] if (len(free) == 1 and H[d, d] > 0) else max(scale, 1e-300))
    return step


def _project_to_surface(s, point, iterations=50, start=None):
    """(u, v) of the point of a dn Surface nearest `point` (grid or given start, Newton)."""
    doms = (s.domain(0), s.domain(1))
    periodic = (s.periodic_u, s.periodic_v)
    if start is None:
        grid = [(u, v) for u in np.linspace(*doms[0], 15) for v in np.linspace(*doms[1], 15)]
        u, v = min(grid, key=lambda q: np.sum((s.evaluate(*q) - point) ** 2))
    else:
        u, v = (_scalar(x, "start") for x in start)

    def settle(x, d):
        (a, b), per = doms[d], periodic[d]
        return float(a + np.mod(x - a, b - a)) if per else float(np.clip(x, a, b))
    u, v = settle(u, 0), settle(v, 1)
    for _ in range(iterations):
        D = s.derivatives(u, v, order=2)
        r = D[0] - point
        g = np.array([r @ D[1], r @ D[2]])
        H = np.array([[D[1] @ D[1] + r @ D[3], D[1] @ D[2] + r @ D[4]],
                      [D[1] @ D[2] + r @ D[4], D[2] @ D[2] + r @ D[5]]])
        step = _bounded_newton_step((u, v), g, H, doms, periodic, D[1] @ D[1] + D[2] @ D[2])
        u, v = settle(u + step[0], 0), settle(v + step[1], 1)
        if np.abs(step).max() < 1e-14:
            break
    return u, v


# ---------------------------------------------------------------- simulation

class Simulation:
    """Dynamics of constrained D-NURBS (§6.3-6.4).

    ``scheme``: "implicit" (eq. 29/31), "explicit" (eq. 47/48) or
    "first_order" (eq. 34/35); ``weights``: "dynamic" or "frozen".
    Options: ``quadrature`` (Gauss points per direction, default degree+2),
    ``threads`` (default 1), ``least_squares`` (meet inconsistent linear
    constraints in the least-squares sense), ``extrapolate`` (eq. 30, default
    True), ``cg_iterations`` (10) and ``cg_tolerance`` (1e-3); dynamic weights:
    ``weight_min`` (projection bound of §5.4, default 0.1 x the smallest
    initial weight), ``weight_penalty`` (c of c |p_w - p_w⁰|², default 0)
    and ``weight_inertia`` (each weight's own mass and damping as a multiple
    of its average share of M and D, default 10: weights of control points
    near the surface, and of planar nets, have almost no inertia of their
    own; 0 gives the raw equations of the paper). None of these changes an
    equilibrium. ``matrix_tolerance`` (dynamic weights, default 0): an
    element keeps its matrices while its control points have moved less than
    this fraction of its size since they were formed (e.g. 1e-3 for
    interactive sculpting, where most of a surface is nearly still).
    """

    def __init__(self, model, material=None, constraints=None, dt=0.01, scheme="implicit", weights="dynamic",
                 quadrature=None, threads=1, least_squares=False, extrapolate=True, cg_iterations=10,
                 cg_tolerance=1e-3, weight_min=0.0, weight_penalty=0.0, weight_inertia=10.0,
                 matrix_tolerance=0.0):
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
                                       _quadrature(quadrature, self._models_in), _int(threads, "threads", 1),
                                       _scalar(weight_min, "weight_min", 0.0),
                                       _scalar(weight_penalty, "weight_penalty", 0.0),
                                       _scalar(weight_inertia, "weight_inertia", 0.0),
                                       _scalar(matrix_tolerance, "matrix_tolerance", 0.0))
        self._sim.extrapolate = bool(extrapolate)
        self._sim.set_cg(_int(cg_iterations, "cg_iterations", 1), _scalar(cg_tolerance, "cg_tolerance"))
        self._force = np.zeros(3)
        self._spring_sets = {}

    # -- state
    @property
    def p(self):
        return np.array(self._sim.p)

    @p.setter
    def p(self, value):
        self._sim.p = _array(value, "p", ndim=1)

    @property
    def velocity(self):
        """ṗ, the backward difference over the last step (zero at rest). Assignable."""
        return np.array(self._sim.velocity)

    @velocity.setter
    def velocity(self, value):
        self._sim.velocity = _array(value, "velocity", ndim=1)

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

    def material(self, model=0):
        """The Material a model simulates with (a copy)."""
        core = self._sim.material(_int(model, "model", 0))
        dim = self._models_in[model].dim
        tension, rigidity = list(core.tension)[:dim], list(core.rigidity)[:dim * (dim + 1) // 2]
        return Material(core.mass, core.damping, tension[0] if dim == 1 else tuple(tension),
                        rigidity[0] if dim == 1 else tuple(rigidity))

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

    def move_spring(self, h, target=None, u=None, v=None, w=None, stiffness=None):
        """Move a spring's target and/or its material point, or change its
        stiffness (>= 0), while simulating; the handle stays valid."""
        patch, params, _t, _k, _s = self._sim.spring(h)
        new = list(params)
        for i, x in enumerate((u, v, w)[:len(params)]):
            if x is not None:
                new[i] = _scalar(x, "uvw"[i])
        changed = any(x is not None for x in (u, v, w))
        if changed:
            Constraints._check_domain(self._models_in[patch], new, "spring")
        self._sim.move_spring(h, None if target is None else _vector3(target, "target"),
                              new if changed else None,
                              None if stiffness is None else _scalar(stiffness, "stiffness", 0.0))

    def remove_spring(self, h):
        self._sim.remove_spring(h)

    def spring(self, h):
        """(model, params, target, stiffness, spread) of a spring."""
        return self._sim.spring(h)

    def add_springs(self, params, targets, stiffness, model=0):
        """Many delta springs at once (data fitting): params (k, dim) material
        points, targets (k, 3), stiffness scalar or (k,). Returns a handle."""
        params, targets, k = self._spring_arrays(params, targets, stiffness, model)
        h = self._sim.add_spring_set(model, params, targets, k)
        self._spring_sets[h] = (params, targets, k)
        return h

    def update_springs(self, h, params=None, targets=None, stiffness=None, model=0):
        """Replace parts of a spring set (e.g. re-estimated correspondences)."""
        old_params, old_targets, old_k = self._spring_sets[h]
        params = old_params if params is None else params
        targets = old_targets if targets is None else targets
        stiffness = old_k if stiffness is None else stiffness
        params, targets, k = self._spring_arrays(params, targets, stiffness, model)
        self._sim.update_spring_set(h, params, targets, k)
        self._spring_sets[h] = (params, targets, k)

    def remove_springs(self, h):
        self._sim.remove_spring_set(h)

    def _spring_arrays(self, params, targets, stiffness, model):
        m = self._models_in[model]
        params = _array(params, "params", ndim=2)
        if params.shape[1] != m.dim:
            raise ValueError("params: expected shape (k, %d), got %s" % (m.dim, params.shape))
        targets = _array(targets, "targets", ndim=2, shape_tail=(3,))
        if targets.shape[0] != params.shape[0]:
            raise ValueError("targets: %d rows for %d params" % (targets.shape[0], params.shape[0]))
        k = np.broadcast_to(_array(stiffness, "stiffness"), (params.shape[0],)).astype(float)
        if np.any(k < 0):
            raise ValueError("stiffness: must be >= 0")
        return params, targets, np.ascontiguousarray(k)

    def set_generalized_force(self, f):
        """A constant generalized force f_p (N,) added as it is, e.g. forces on a
        derived surface mapped to these models' coordinates by the chain rule."""
        self._sim.set_generalized_force(_array(f, "f", ndim=1))

    # -- elements (trimming, sampled densities)
    def elements(self, model=0):
        """(n_elements, 2, dim) lower and upper parametric corners of the elements."""
        return np.array([self._sim.element_box(model, e) for e in range(self._sim.element_count(model))])

    def quadrature(self, element, model=0):
        """(points (k, dim), weights (k,)) of one element's quadrature rule."""
        pts, wts = self._sim.element_rule(model, element)
        return np.array(pts), np.array(wts)

    def set_quadrature(self, element, points, weights, model=0):
        """Replace one element's rule (points inside its box; empty = no material).

        Restarts the motion from rest (the matrices are re-formed)."""
        m = self._models_in[model]
        pts = np.array(points, dtype=float).reshape(-1, m.dim)
        wts = np.array(weights, dtype=float).ravel()
        self._sim.set_element_rule(model, element, pts, wts)

    def set_quadratures(self, rules, model=0):
        """Replace several elements' rules at once: rules is a list of
        (element, points (k, dim), weights (k,)); the matrices are re-formed once."""
        m = self._models_in[model]
        elements, pts, wts = [], [], []
        for e, points, weights in rules:
            elements.append(int(e))
            pts.append(np.array(points, dtype=float).reshape(-1, m.dim))
            wts.append(np.array(weights, dtype=float).ravel())
        self._sim.set_element_rules(model, elements, pts, wts)

    def set_density(self, element, samples, model=0):
        """Densities at one element's quadrature points: (k, kinds) with kinds
        mass, damping, tension per parameter, rigidity per second derivative."""
        self._sim.set_element_density(model, element, _array(samples, "samples", ndim=2))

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
