# SPDX-License-Identifier: GPL-3.0-or-later
"""Independent measurement of continuity across a seam edge between two faces.

This module deliberately shares no code with the rounding construction: it only
uses Part's own evaluators (``Surface.parameter``, ``Surface.getDN``,
``Face.normalAt`` where S_u x S_v degenerates) so that it can judge any shape,
including OpenCASCADE's own fillets.  At each sample point P of the seam edge (tangent t) it projects P onto
both faces and compares

* G0: the distance between the two foot points (mm),
* G1: the angle between the two oriented face normals (degrees),
* G2: the jump of the normal curvature in the direction across the seam,
  d = n x t, kappa = II(d, d) / I(d, d) (1/mm).  Multiplied by a blend radius r
  this is the dimensionless ``r_dk``: a rolling-ball fillet meeting a plane
  gives exactly 1.
"""

import math

import numpy as np
import FreeCAD
import Part

__all__ = ["seam_continuity", "shape_seams", "normal_curvature", "new_faces"]

# surfaces whose Surface.parameter is closed-form (a cheap, exact projection)
_ANALYTIC = ("Plane", "Cylinder", "Cone", "Sphere", "Toroid")

# Normals further apart than 1 degree anywhere: a sharp edge, curvature not compared.
_SMOOTH_COS = math.cos(math.radians(1.0))


def normal_curvature(surface, u, v, direction, normal, first_derivatives=None):
    """Normal curvature of ``surface`` at (u, v) in the 3D tangent ``direction``.

    ``normal`` (3,) is the oriented unit normal that gives the curvature its sign.
    The direction is expressed in the (S_u, S_v) basis by least squares, then
    kappa = II(w, w) / I(w, w) with the fundamental forms built from getDN.
    first_derivatives : (S_u, S_v) at (u, v) when the caller has them already.
    (Plain floats and FreeCAD vectors: numpy costs microseconds per 3-vector.)
    """
    d = _vector(direction)
    n = _vector(normal)
    if first_derivatives is None:
        su = surface.getDN(u, v, 1, 0)
        sv = surface.getDN(u, v, 0, 1)
    else:
        su, sv = first_derivatives
    e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
    du, dv = su.dot(d), sv.dot(d)
    det = e * g - f * f
    a = (g * du - f * dv) / det
    b = (e * dv - f * du) / det
    first = a * a * e + 2 * a * b * f + b * b * g
    second = (a * a * surface.getDN(u, v, 2, 0).dot(n) + 2 * a * b * surface.getDN(u, v, 1, 1).dot(n)
              + b * b * surface.getDN(u, v, 0, 2).dot(n))
    return second / first


def _vector(x):
    return x if isinstance(x, FreeCAD.Vector) else FreeCAD.Vector(float(x[0]), float(x[1]),
                                                                  float(x[2]))


class _Projector:
    """Orthogonal projection onto one face's surface along a seam.

    Each point starts Newton's method on (S - x) . S_u = (S - x) . S_v = 0 from the
    seam's own curve on the face when it has one (a start only: Newton still finds
    the foot), else from the previous foot point (the seam is sampled in order),
    else from a coarse grid (from OpenCASCADE's projection on an analytic surface,
    where it is exact and cheap); OpenCASCADE's projection is the fallback when
    Newton does not converge.  Each Surface.parameter call on a large B-spline
    surface costs about a millisecond; a Newton step, a few microseconds.
    """

    def __init__(self, face, edge=None):
        self.face = face
        self.surface = face.Surface        # each access copies the geometry
        self.sign = -1.0 if face.Orientation == "Reversed" else 1.0
        self.analytic = type(self.surface).__name__ in _ANALYTIC
        self.uv = None
        self.pcurve = None
        if edge is not None:
            try:
                found = face.curveOnSurface(edge)
            except Exception:
                found = None
            if found is not None:
                self.pcurve = found[0]

    def _newton(self, x, u, v):
        """Foot point by Gauss-Newton on |S(u, v) - x|^2 from (u, v), each step kept only
        while the distance falls (so it ends at a minimum, never at a saddle).  The
        sampled points lie on the surface, so the residual vanishes at the solution
        and the iteration converges quadratically."""
        s = self.surface
        # the foot point is returned with (u, v): evaluated here already, foot() need
        # not evaluate it again
        foot = s.value(u, v)
        r = foot - x
        dist = r.dot(r)
        scale = 1e-12 * (1.0 + x.Length)
        if dist <= scale * scale:
            return u, v, foot        # the start is on the surface at x: it is the foot
        for _ in range(30):
            su = s.getDN(u, v, 1, 0)
            sv = s.getDN(u, v, 0, 1)
            e, f, g = su.dot(su), su.dot(sv), sv.dot(sv)
            p, q = -r.dot(su), -r.dot(sv)
            det = e * g - f * f
            if det == 0.0:
                raise ArithmeticError("singular")
            du, dv = (g * p - f * q) / det, (e * q - f * p) / det
            step = 1.0
            while step > 1e-4:
                foot_new = s.value(u + step * du, v + step * dv)
                r_new = foot_new - x
                d_new = r_new.dot(r_new)
                if d_new < dist:
                    break
                step *= 0.5
            else:
                break                                  # no descent left: at the minimum
            u, v, foot, r, dist = u + step * du, v + step * dv, foot_new, r_new, d_new
            if step * (abs(du) * math.sqrt(e) + abs(dv) * math.sqrt(g)) < scale:
                return u, v, foot
        # stopped without a tiny step: accept only a point that is (nearly) on the surface
        if math.sqrt(dist) < 1e-9 * (1.0 + x.Length):
            return u, v, foot
        raise ArithmeticError("no convergence")

    def _nearest_grid_point(self, x, count=16):
        """(u, v) of the nearest of count x count points over the face's parameter box.

        A start for Newton's method; far cheaper than OpenCASCADE's projection,
        which builds a search grid of its own on every call."""
        u0, u1, v0, v1 = self.face.ParameterRange
        best, best_uv = None, None
        for u in np.linspace(u0, u1, count):
            for v in np.linspace(v0, v1, count):
                d = self.surface.value(u, v).distanceToPoint(x)
                if best is None or d < best:
                    best, best_uv = d, (u, v)
        return best_uv

    def foot(self, point, t=None):
        """(u, v), foot point (3,), oriented unit normal (3,) and (S_u, S_v) of ``point``
        (``t``: its parameter on the seam edge, for the first start)."""
        x = point
        found = None
        starts = []
        # the seam's own curve on the face lands next to the foot point (Newton then
        # confirms it in a step or two); the previous foot point is the next best start
        if self.pcurve is not None and t is not None:
            p = self.pcurve.value(t)
            starts.append((p.x, p.y))
        if self.uv is not None:
            starts.append(self.uv)
        for start in starts:
            try:
                found = self._newton(x, *start)
                break
            except ArithmeticError:
                found = None
        if found is None:
            try:
                start = (self.surface.parameter(point) if self.analytic
                         else self._nearest_grid_point(x))
                found = self._newton(x, *start)
            except ArithmeticError:
                uv = self.surface.parameter(point)
                found = uv[0], uv[1], self.surface.value(*uv)
        u, v, foot = found
        self.uv = (u, v)
        # the face's normal is S_u x S_v turned with the face's orientation, as
        # Face.normalAt computes it (a quarter of its cost, and the curvature needs S_u,
        # S_v anyway); where S_u and S_v are nearly parallel (sine below 1e-7, the
        # threshold of OpenCASCADE's CSLib::Normal there) normalAt's own higher-order
        # rule decides
        su, sv = self.surface.getDN(u, v, 1, 0), self.surface.getDN(u, v, 0, 1)
        normal = su.cross(sv)
        if normal.Length > 1e-7 * su.Length * sv.Length:
            normal = normal * (self.sign / normal.Length)
        else:
            normal = self.face.normalAt(u, v)
            normal.normalize()
        return u, v, foot, normal, (su, sv)


def seam_continuity(edge, face_a, face_b, samples=64, radius=None):
    """Measure G0/G1/G2 continuity of ``face_a`` and ``face_b`` along ``edge``.

    Parameters
    ----------
    edge : Part.Edge shared by both faces (any edge lying on both works).
    face_a, face_b : Part.Face.
    samples : int, number of points, placed at the midpoints of ``samples`` equal
        parameter intervals (the end vertices are avoided: faces may legitimately
        meet other faces there).
    radius : float or None, scale for the dimensionless curvature jump.

    Returns
    -------
    dict with ``gap`` (mm), ``angle`` (degrees), ``smooth`` (the normals agree
    within 1 degree everywhere), ``dk`` (1/mm, max |kappa_a - kappa_b|), ``r_dk``
    (radius * dk), ``dk_mean`` and the per-sample lists ``kappa_a``, ``kappa_b``
    (1/mm) and ``points`` (x, y, z); the curvature entries are None / empty at a
    sharp edge.
    """
    first, last = edge.ParameterRange
    proj_a, proj_b = _Projector(face_a, edge), _Projector(face_b, edge)
    surf_a, surf_b = proj_a.surface, proj_b.surface
    gap = angle = dk = 0.0
    smooth = True
    kappa_a, kappa_b, points = [], [], []
    for k in range(samples):
        t = first + (last - first) * (k + 0.5) / samples
        point = edge.valueAt(t)
        tangent = edge.tangentAt(t)
        ua, va, foot_a, n_a, d_a = proj_a.foot(point, t)
        ub, vb, foot_b, n_b, d_b = proj_b.foot(point, t)
        gap = max(gap, foot_a.distanceToPoint(foot_b))
        cos = n_a.dot(n_b)
        angle = max(angle, math.degrees(math.atan2(n_a.cross(n_b).Length, cos)))
        if not smooth or cos < _SMOOTH_COS:
            smooth = False                    # a sharp edge: no common tangent plane
            continue
        across = n_a.cross(tangent)
        across.normalize()
        ka = normal_curvature(surf_a, ua, va, across, n_a, d_a)
        kb = normal_curvature(surf_b, ub, vb, across, n_b, d_b)
        kappa_a.append(float(ka))
        kappa_b.append(float(kb))
        points.append((point.x, point.y, point.z))
        dk = max(dk, abs(ka - kb))
    if not smooth:
        dk = None
        kappa_a, kappa_b, points = [], [], []
    jumps = np.abs(np.array(kappa_a) - np.array(kappa_b))
    return {
        "gap": gap,
        "angle": angle,
        "smooth": smooth,
        "dk": dk,
        "dk_mean": float(jumps.mean()) if len(jumps) else None,
        "r_dk": None if radius is None or dk is None else radius * dk,
        "kappa_a": kappa_a,
        "kappa_b": kappa_b,
        "points": points,
    }


def shape_seams(shape, faces, samples=64, radius=None):
    """Measure every edge where one of ``faces`` meets another face of ``shape``.

    ``faces`` are faces of ``shape`` (e.g. the blend faces of a rounded solid).
    Returns a list of dicts as from :func:`seam_continuity`, each with the extra
    keys ``edge`` (Part.Edge) and ``faces`` (pair of face indices, 1-based like
    FreeCAD's ``FaceN`` names).  ``smooth`` tells seams from sharp end edges.
    """
    all_faces = list(shape.Faces)

    def index_of(face):
        for i, candidate in enumerate(all_faces):
            if candidate.isSame(face):
                return i + 1
        raise ValueError("face is not part of the shape")

    results = []
    done = set()
    for face in faces:
        for edge in face.Edges:
            if edge.Degenerated or edge.hashCode() in done:
                continue
            done.add(edge.hashCode())
            owners = shape.ancestorsOfType(edge, Part.Face)
            distinct = []
            for owner in owners:
                if not any(owner.isSame(d) for d in distinct):
                    distinct.append(owner)
            if len(distinct) != 2:
                continue                                   # a seam of a periodic face
            result = seam_continuity(edge, distinct[0], distinct[1], samples, radius)
            result["edge"] = edge
            result["faces"] = (index_of(distinct[0]), index_of(distinct[1]))
            results.append(result)
    return results


def interior_point(face):
    """A point of ``face`` inside its trimmed domain (FreeCAD.Vector)."""
    u0, u1, v0, v1 = face.ParameterRange
    coarse = (0.5, 0.37, 0.63, 0.21, 0.79, 0.1, 0.9)
    # then a fine grid: a narrow L-shaped face (a plane trimmed along two blends
    # mitred past a concave corner) can miss every coarse point
    fine = tuple((k + 0.5) / 48 for k in range(48))
    for fractions in (coarse, fine):
        for fu in fractions:
            for fv in fractions:
                u, v = u0 + fu * (u1 - u0), v0 + fv * (v1 - v0)
                if face.isPartOfDomain(u, v):
                    return face.Surface.value(u, v)
    raise LookupError("no interior point found")


def new_faces(original, result):
    """Faces of ``result`` that lie on no face surface of ``original`` (the blends).

    Works for any operation (ours, Part Fillet): a face is new when a point inside
    it is off every original face's surface.
    """
    out = []
    for face in result.Faces:
        probe = interior_point(face)
        if all(old.Surface.value(*old.Surface.parameter(probe)).distanceToPoint(probe) > 1e-6
               for old in original.Faces):
            out.append(face)
    return out
