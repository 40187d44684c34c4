# SPDX-License-Identifier: GPL-3.0-or-later
"""Vectorized evaluation of the geometry records of a BREP text (_ffd_brep).

After ``shape.toNurbs()`` every 3D curve and surface is a B-spline (rational or
not, periodic or not) and 2D curves are B-splines or lines. Periodic B-splines
are unwrapped once by OpenCASCADE (``setNotPeriodic``, exact, same parameter on
the first period) and evaluated with the parameter brought back into that
period.
"""

import numpy as np

from . import _ffd_brep as brep
from ._ffd_basis import basis_matrix, tensor_grid
from ._ffd_errors import FFDFailure


def _flat(knots, mults):
    return np.repeat(np.asarray(knots, float), np.asarray(mults, int))


def _unperiodic_curve(rec, dim):
    import FreeCAD
    import Part

    if dim == 3:
        curve = Part.BSplineCurve()
        poles = [FreeCAD.Vector(*p) for p in rec["poles"]]
    else:
        curve = Part.Geom2d.BSplineCurve2d()
        poles = [FreeCAD.Base.Vector2d(*p) for p in rec["poles"]]
    curve.buildFromPolesMultsKnots(poles, [int(m) for m in rec["mults"]], [float(k) for k in rec["knots"]],
                                   True, rec["degree"], [float(w) for w in rec["weights"]])
    curve.setNotPeriodic()
    if dim == 3:
        poles = np.array([[p.x, p.y, p.z] for p in curve.getPoles()])
    else:
        poles = np.array([[p.x, p.y] for p in curve.getPoles()])
    return dict(rec, poles=poles, weights=np.array(curve.getWeights()), knots=np.array(curve.getKnots()),
                mults=np.array(curve.getMultiplicities()), periodic=False)


class BSplineCurveRecord:
    """A curve record of type 7 (dim 2 or 3): ``values(t)`` (m, dim)."""

    def __init__(self, rec, dim):
        self.period = None
        if rec["periodic"]:
            self.period = (float(rec["knots"][0]), float(rec["knots"][-1] - rec["knots"][0]))
            rec = _unperiodic_curve(rec, dim)
        self.degree = rec["degree"]
        self.flat = _flat(rec["knots"], rec["mults"])
        self.knots = np.asarray(rec["knots"], float)
        self.continuity = self.degree - np.asarray(rec["mults"], int)
        self.homogeneous = np.hstack([rec["poles"] * rec["weights"][:, None], rec["weights"][:, None]])

    def wrap(self, t):
        t = np.asarray(t, float)
        if self.period is None:
            return t
        start, length = self.period
        return start + np.mod(t - start, length)

    def values(self, t):
        H = basis_matrix(self.flat, self.degree, self.wrap(t)) @ self.homogeneous
        return H[:, :-1] / H[:, -1:]

    def breaks(self, a, b):
        """(knots, continuity order at each) covering [a, b] (every period)."""
        return _repeat_periods(self.knots, self.continuity, self.period, a, b)


def _repeat_periods(knots, continuity, period, a, b):
    if period is None:
        return knots, continuity
    start, length = period
    shifts = np.arange(np.floor((a - start) / length) - 1, np.ceil((b - start) / length) + 1)
    return ((knots[None, :] + length * shifts[:, None]).ravel(),
            np.tile(continuity, shifts.size))


class Line2dRecord:
    def __init__(self, tokens):
        x, y, dx, dy = (float(v) for v in tokens[1:5])
        self.origin, self.direction = np.array([x, y]), np.array([dx, dy])

    def values(self, t):
        return self.origin + np.asarray(t, float)[:, None] * self.direction


def curve2d(tokens):
    """An evaluator of a 2D curve record (B-spline, line, or a trimmed one of those)."""
    kind = tokens[0]
    if kind == "7":
        return BSplineCurveRecord(brep.bspline_curve(tokens, 2), 2)
    if kind == "1":
        return Line2dRecord(tokens)
    if kind == "8":
        return curve2d(tokens[3:])  # the trimming range is the edge's own
    raise FFDFailure("2D curve records of type %s are not supported (after conversion to NURBS "
                     "every 2D curve should be a B-spline or a line)" % kind)


def curve3d(tokens):
    if tokens[0] != "7":
        raise FFDFailure("3D curve record of type %s after conversion to NURBS" % tokens[0])
    return BSplineCurveRecord(brep.bspline_curve(tokens, 3), 3)


class BSplineSurfaceRecord:
    """A surface record of type 9: ``grid(us, vs)`` (mu, mv, 3)."""

    def __init__(self, tokens):
        if tokens[0] != "9":
            raise FFDFailure("surface record of type %s after conversion to NURBS" % tokens[0])
        rec = brep.bspline_surface(tokens)
        self.periods = [None, None]
        if any(rec["periodic"]):
            rec = self._unperiodic(rec)
        self.degrees = rec["degrees"]
        self.knots = [np.asarray(k, float) for k in rec["knots"]]
        self.continuity = [p - np.asarray(m, int) for p, m in zip(self.degrees, rec["mults"])]
        self.flat = [_flat(k, m) for k, m in zip(rec["knots"], rec["mults"])]
        w = rec["weights"]
        self.homogeneous = np.concatenate([rec["poles"] * w[..., None], w[..., None]], axis=2)
        self.domain = [(self.flat[d][self.degrees[d]], self.flat[d][-self.degrees[d] - 1]) for d in (0, 1)]

    def _unperiodic(self, rec):
        import FreeCAD
        import Part

        s = Part.BSplineSurface()
        poles = [[FreeCAD.Vector(*p) for p in row] for row in rec["poles"]]
        s.buildFromPolesMultsKnots(poles, [int(m) for m in rec["mults"][0]], [int(m) for m in rec["mults"][1]],
                                   [float(k) for k in rec["knots"][0]], [float(k) for k in rec["knots"][1]],
                                   rec["periodic"][0], rec["periodic"][1], rec["degrees"][0], rec["degrees"][1],
                                   [[float(w) for w in row] for row in rec["weights"]])
        for d in (0, 1):
            if rec["periodic"][d]:
                k = rec["knots"][d]
                self.periods[d] = (float(k[0]), float(k[-1] - k[0]))
        if rec["periodic"][0]:
            s.setUNotPeriodic()
        if rec["periodic"][1]:
            s.setVNotPeriodic()
        return dict(rec, poles=np.array([[[p.x, p.y, p.z] for p in row] for row in s.getPoles()]),
                    weights=np.array(s.getWeights()),
                    knots=(np.array(s.getUKnots()), np.array(s.getVKnots())),
                    mults=(np.array(s.getUMultiplicities()), np.array(s.getVMultiplicities())),
                    periodic=(False, False))

    def wrap(self, d, x):
        x = np.asarray(x, float)
        if self.periods[d] is None:
            return x
        start, length = self.periods[d]
        return start + np.mod(x - start, length)

    def grid(self, us, vs):
        Bu = basis_matrix(self.flat[0], self.degrees[0], self.wrap(0, us))
        Bv = basis_matrix(self.flat[1], self.degrees[1], self.wrap(1, vs))
        H = tensor_grid(Bu, self.homogeneous, Bv)
        return H[..., :3] / H[..., 3:]

    def breaks(self, d, a, b):
        """(knots, continuity order at each) of direction d covering [a, b]."""
        return _repeat_periods(self.knots[d], self.continuity[d], self.periods[d], a, b)
