# SPDX-License-Identifier: GPL-3.0-or-later
"""The runtime seam check of a rounded solid: continuity.py's numbers, compiled.

``validation.validate`` measures every seam where a new face meets another face at
the end of every rounding.  The independent checker (continuity.py) does that in
Python over FreeCAD's evaluators; here the same measurement (the same samples, the
projection started from the edge's curves on the faces, the same normal, the same
1-degree smooth test and normal curvature across the seam) runs in C++
(solver_cpp/src/seam_check.cpp) on the faces' elementary and B-spline surfaces,
read off the solid itself.  Python only gathers, per seam, the edge's sample
points and tangents and the curves' (u, v) there.  A seam on a face of any other
surface type, or one whose projection the compiled path cannot finish (no
convergence from the edge's curve, a degenerate normal), is measured by
continuity.seam_continuity itself, so the numbers are the checker's either way
(to round-off, ~1e-12).  continuity.py stays the judge that tests and the bench
use: it shares no code with this module or with the construction.
"""

import math

from . import call_cache, continuity
from .analytic_surface import KINDS as _ANALYTIC, describe as _describe_analytic
from .bspline_native import describe as _describe_bspline
from .. import solver

__all__ = ["ShapeSeams", "seam_numbers"]

# continuity.py's smooth test: normals further apart than 1 degree anywhere
_SMOOTH_COS = math.cos(math.radians(1.0))


def _native(face):
    """(C++ evaluator or None, orientation sign) of a face's surface (once per face
    within a rounding: a later pass checks the faces an earlier one did)."""
    return call_cache.per_face("seam_native", face, _describe)


def _describe(face):
    sign = -1.0 if face.Orientation == "Reversed" else 1.0
    surface = face.Surface                 # each access copies the geometry
    kind = type(surface).__name__
    if kind in _ANALYTIC:
        return _describe_analytic(surface, sign), sign
    if kind == "BSplineSurface":
        return _describe_bspline(surface), sign
    return None, sign


def _starts(curve, ts):
    """(u, v) of the edge's curve on a face at the edge parameters ``ts``: a Line2d's
    own arithmetic (Geom2d_Line: location + t direction, the same floating-point
    operations, so the same numbers), any other curve by its own evaluation."""
    if type(curve).__name__ == "Line2d":
        location, direction = curve.Location, curve.Direction
        x, y, dx, dy = location.x, location.y, direction.x, direction.y
        return [(x + t * dx, y + t * dy) for t in ts]
    value = curve.value
    return [value(t) for t in ts]


def _compiled(edge, face_a, face_b, side_a, side_b, samples):
    """The core's measurement dict, or None where the Python checker must measure."""
    (native_a, sign_a), (native_b, sign_b) = side_a, side_b
    if native_a is None or native_b is None:
        return None
    curve_a, curve_b = face_a.curveOnSurface(edge), face_b.curveOnSurface(edge)
    if curve_a is None or curve_b is None:
        return None                        # no start on the face: the checker's grid search
    first, last = edge.ParameterRange
    # continuity.seam_continuity's samples, in its arithmetic
    ts = [first + (last - first) * (k + 0.5) / samples for k in range(samples)]
    value, tangent = edge.valueAt, edge.tangentAt
    result = solver._core().measure_seam(
        native_a, sign_a, native_b, sign_b, [value(t) for t in ts], [tangent(t) for t in ts],
        _starts(curve_a[0], ts), _starts(curve_b[0], ts), _SMOOTH_COS)
    return result if result["status"] == "measured" else None


def seam_numbers(edge, face_a, face_b, samples, radius=None, sides=None):
    """continuity.seam_continuity's gap, angle, smooth, dk, r_dk, kappa_a and kappa_b
    for ``edge`` between ``face_a`` and ``face_b``.

    sides : ((evaluator, sign), (evaluator, sign)) of the two faces when the caller
        has described them already (ShapeSeams caches them per face).
    Adds ``compiled`` (bool): whether the C++ path measured it.
    """
    if sides is None:
        sides = (_native(face_a), _native(face_b)) if solver.available() else ((None, 1.0),) * 2
    result = _compiled(edge, face_a, face_b, sides[0], sides[1], samples)
    if result is None:
        result = continuity.seam_continuity(edge, face_a, face_b, samples, radius)
        result["compiled"] = False
        return result
    dk = result["dk"]
    return {"gap": result["gap"], "angle": result["angle"], "smooth": result["smooth"], "dk": dk,
            "r_dk": None if radius is None or dk is None else radius * dk,
            "kappa_a": result["kappa_a"], "kappa_b": result["kappa_b"], "compiled": True}


class ShapeSeams:
    """The faces of one solid indexed once: which face is which (by hash code, then
    isSame), which faces own each edge, each face's C++ evaluator, and each seam's
    numbers (a seam two groups share is measured once)."""

    def __init__(self, shape, samples, radius=None):
        self.faces = shape.Faces
        self.samples, self.radius = samples, radius
        self._by_hash = {}
        for i, face in enumerate(self.faces):
            self._by_hash.setdefault(face.hashCode(), []).append(i)
        self._owners = None
        self._sides = {}
        self._measured = {}
        self._compiled = bool(solver.available())

    def index_of(self, face):
        """0-based index of the solid's face that isSame ``face``, or None."""
        for i in self._by_hash.get(face.hashCode(), ()):
            if self.faces[i].isSame(face):
                return i
        return None

    def _edge_owners(self):
        """hash code -> [(edge, [face indices, ascending])]: the order in which
        Shape.ancestorsOfType lists them (the solid's face order)."""
        owners = {}
        for i, face in enumerate(self.faces):
            for edge in face.Edges:
                bucket = owners.setdefault(edge.hashCode(), [])
                for known, indices in bucket:
                    if known.isSame(edge):
                        if indices[-1] != i:
                            indices.append(i)
                        break
                else:
                    bucket.append((edge, [i]))
        return owners

    def owners(self, edge):
        """Indices of the distinct faces that own ``edge``."""
        if self._owners is None:
            self._owners = self._edge_owners()
        bucket = self._owners.get(edge.hashCode(), ())
        if len(bucket) == 1:
            return bucket[0][1]
        for known, indices in bucket:
            if known.isSame(edge):
                return indices
        return []

    def _side(self, i):
        if i not in self._sides:
            self._sides[i] = _native(self.faces[i]) if self._compiled else (None, 1.0)
        return self._sides[i]

    def seams(self, indices):
        """continuity.shape_seams for the faces ``indices`` (0-based, in the solid's
        order): one dict per edge where one of them meets another face, with
        ``faces`` (pair of 1-based indices) and ``edge``."""
        results = []
        done = set()
        for i in indices:
            for edge in self.faces[i].Edges:
                code = edge.hashCode()
                if edge.Degenerated or code in done:
                    continue
                done.add(code)
                owners = self.owners(edge)
                if len(owners) != 2:
                    continue                                   # a seam of a periodic face
                a, b = owners
                key = (code, a, b)
                if key not in self._measured:
                    result = seam_numbers(edge, self.faces[a], self.faces[b], self.samples,
                                          self.radius, (self._side(a), self._side(b)))
                    result["edge"] = edge
                    result["faces"] = (a + 1, b + 1)
                    self._measured[key] = result
                results.append(self._measured[key])
        return results
