# SPDX-License-Identifier: GPL-3.0-or-later
"""Where a blend runs into an end face: the blend's boundary curve on that face.

The blend of an open edge is built a little longer than the edge and then cut
by the face at each end (the face meeting the edge's vertex).  The cut is found
in the blend's parameter plane: for each v, t(v) solves
dist_signed(B(t, v), end face surface) = 0 by Newton's method (d/dt of the
signed distance is B_t . n).  The 2D curve (t(v), v) is interpolated and refined
until its image lies on the end face within tolerance.
"""

import numpy as np
import FreeCAD
import Part

from .call_cache import oriented
from .spline_interp import SPARSE_FROM, interpolate, interpolation_basis



class _Distance:
    """Signed distance to the end face's surface, each foot point found from the
    previous one (the cut is traced in small steps).  Points and normals are
    FreeCAD vectors: the march evaluates it hundreds of times per cut, and a numpy
    array per 3-vector costs more than the arithmetic."""

    def __init__(self, end):
        self.end = end
        self.uv = None

    def __call__(self, x):
        end = self.end
        u, v = self.uv = end.parameter(x, near=self.uv)
        s = end.surface
        n = end._unit_normal(s.getDN(u, v, 1, 0), s.getDN(u, v, 0, 1))[0]
        return (x - s.value(u, v)).dot(n), n


def _root(surface, end, v, t, tol, max_iter=50):
    for _ in range(max_iter):
        g, n = end(surface.value(t, v))
        if abs(g) <= tol:
            return t
        slope = surface.getDN(t, v, 1, 0).dot(n)
        if abs(slope) < 1e-12:
            break
        step = g / slope
        # where the surfaces nearly touch (a miter fading out) the slope is tiny:
        # never jump further than the distance itself suggests
        bound = 10 * abs(g) + 1e-3
        t -= min(max(step, -bound), bound)
    raise ArithmeticError("the blend does not cross the end face")


# the cut's first samples in v (np.linspace's values, as the march has always used)
_FIRST_SAMPLES = tuple(np.linspace(0.0, 1.0, 6))


def _through(basis, params, values, mids):
    """(poles (count, 2) interpolating ``values`` (N, 2) at ``params``, their curve's
    points (len(mids), 2) at ``mids``): spline_interp.interpolate's dense solve with
    the basis evaluated once at the samples and the midpoints together (each row is
    its parameter's own de Boor values, the same numbers either way)."""
    n = len(params)
    if n >= SPARSE_FROM:
        poles = interpolate(basis, params, values)
        return poles, basis.matrix(mids) @ poles
    rows = basis.matrix(np.concatenate([np.asarray(params, dtype=float), mids]))
    poles = np.linalg.solve(rows[:n], values)
    return poles, rows[n:] @ poles


class EndCut:
    """The cut of ``surface`` (Part.BSplineSurface, v in [0, 1]) by ``face``.

    ``curve2d`` : Part.Geom2d.BSplineCurve2d (t(s), s), s in [0, 1];
    ``t0``, ``t1`` : the blend parameters t where the cut meets v = 0 and v = 1;
    ``edge`` : the Part.Edge on the blend surface.
    """

    def __init__(self, surface, face, t_guess, tol=1e-9, max_samples=200, fixed=None):
        """fixed : {v: t} cut parameters known beforehand (where the blend only touches
        the face tangentially and Newton's method cannot find them accurately)."""
        end = _Distance(oriented(face))
        vs = list(_FIRST_SAMPLES)
        ts = dict(fixed or {})
        # march from the free end: where the cut is fixed (a miter fading out at p_T)
        # the surfaces touch and Newton's method has no slope to start from
        backward = 0.0 in ts and 1.0 not in ts
        while True:
            guess = t_guess
            for v in (reversed(vs) if backward else vs):
                if v not in ts:
                    ts[v] = _root(surface, end, v, guess, tol * 0.1)
                guess = ts[v]
            basis = interpolation_basis(vs, 5)
            mids = 0.5 * (np.array(vs[:-1]) + np.array(vs[1:]))
            poles, at_mids = _through(basis, vs, np.array([(ts[v], v) for v in vs]), mids)
            worst, new = 0.0, []
            for sm, (t, v) in zip(mids, at_mids):
                g, _ = end(surface.value(t, v))
                worst = max(worst, abs(g))
                if abs(g) > tol:
                    new.append(sm)
            if not new:
                break
            if len(vs) + len(new) > max_samples:
                raise ArithmeticError("end cut too wiggly (%.2g mm)" % worst)
            vs = sorted(vs + new)
        knots, mults = basis.occ_knots()
        curve = Part.Geom2d.BSplineCurve2d()
        curve.buildFromPolesMultsKnots([FreeCAD.Base.Vector2d(*p) for p in poles.tolist()],
                                       mults, knots, False, basis.degree)
        self.curve2d = curve
        self.t0, self.t1 = float(ts[0.0]), float(ts[1.0])
        self.deviation = worst
        self._surface = surface
        self._edge = None

    @property
    def edge(self):
        """The Part.Edge on the blend surface, made when first asked for: where the
        cut is an isoline the blend face's own boundary edge stands in for it."""
        if self._edge is None:
            self._edge = self.curve2d.toShape(self._surface, 0.0, 1.0)
        return self._edge

    @edge.setter
    def edge(self, edge):
        self._edge = edge

    def isoline(self, tol=1e-12):
        """t of the cut when it is the isoline t = const (an end face square to the
        spine, where the sections lie in it), else None."""
        ts = [p.x for p in self.curve2d.getPoles()]
        if max(ts) - min(ts) <= tol * max(1.0, abs(self.t0)):
            return self.t0
        return None
