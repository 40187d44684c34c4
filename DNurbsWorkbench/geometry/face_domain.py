# SPDX-License-Identifier: GPL-3.0-or-later
"""Whether a point of a face's surface lies on the trimmed face, asked many times.

``Face.isPartOfDomain(u, v)`` builds OpenCASCADE's 2D classifier
(BRepTopAdaptor_FClass2d: a polygon of every wire's curves on the face) on every
call, about 25 microseconds, and the radius check asks it at nine probes on both
faces of every edge.  On a plane face whose boundary curves are straight
segments and whole circles, the face's parameter domain is exactly the region
those curves bound (even-odd over all wires: the holes are inside the outer
wire), so a point farther than a small margin from every boundary curve is
classified here without OpenCASCADE; anything else, and every point outside or
near the boundary, is handed to ``isPartOfDomain`` as before.  A curved face
whose curves on the surface are all straight (a torus, sphere or cylinder face
bounded by isolines, its seam walked both ways) is classified the same way when
those segments, in the order its wires walk them, close into loops: then they
bound its parameter domain as OpenCASCADE's polygon does (a point a period away
falls outside them and goes to OpenCASCADE, which wraps it).

Only the answer "inside" is given here: OpenCASCADE counts points within its
tolerance of the boundary (ON) as part of the domain, and that band depends on
the edges' tolerances, so an outside point is always asked to OpenCASCADE.
"""

import math

from .call_cache import oriented

# points closer than this to a boundary curve (parameter units, relative to the
# face's size) are left to OpenCASCADE: far above the round-off of both polygons
MARGIN = 1e-7


class FaceDomain:
    """``contains(u, v)`` == ``face.isPartOfDomain(u, v)``, cheaper where it can be."""

    def __init__(self, face):
        self.face = face
        self.segments, self.circles = _boundary(face)
        if self.segments is not None:
            box = face.ParameterRange
            self.margin = MARGIN * max(1.0, box[1] - box[0], box[3] - box[2])

    def contains(self, u, v):
        if self.segments is not None and self._surely_inside(u, v):
            return True
        return self.face.isPartOfDomain(u, v)

    def _surely_inside(self, u, v):
        """True when (u, v) lies inside the boundary and off it by more than the margin."""
        margin = self.margin
        inside = False
        for cu, cv, radius in self.circles:
            d = math.hypot(u - cu, v - cv)
            if abs(d - radius) <= margin:
                return False
            inside ^= d < radius
        for u0, v0, u1, v1 in self.segments:
            if _distance_to_segment(u, v, u0, v0, u1, v1) <= margin:
                return False
            # even-odd crossing of the ray from (u, v) towards +u
            if (v0 > v) != (v1 > v):
                if u < u0 + (v - v0) * (u1 - u0) / (v1 - v0):
                    inside = not inside
        return inside


def _boundary(face):
    """(segments [(u0, v0, u1, v1)], circles [(cu, cv, radius)]) of a plane face's
    boundary curves on the face, or (None, None) when another kind of face or curve
    (an arc, a spline) bounds it."""
    if not oriented(face).flat:            # the call's shared copy of face.Surface
        return _line_loops(face), []
    segments, circles = [], []
    for edge in face.Edges:
        try:
            found = face.curveOnSurface(edge)
        except Exception:
            found = None
        if found is None:
            return None, None
        curve, first, last = found[0], found[1], found[2]
        kind = type(curve).__name__
        if kind in ("Line2d", "Line2dSegment"):
            a, b = curve.value(first), curve.value(last)
            segments.append((a.x, a.y, b.x, b.y))
        elif kind == "Circle2d" and edge.isClosed() and \
                abs(last - first - 2.0 * math.pi) < 1e-12:
            centre = curve.Location
            circles.append((centre.x, centre.y, curve.Radius))
        else:
            return None, None
    return segments, circles


def _line_loops(face, tol=1e-9):
    """Segments [(u0, v0, u1, v1)] of a face's curves on the surface, every edge of
    every wire as the wire walks it (a seam twice, once per side), or None when one
    is not a straight line or they do not close into loops within ``tol`` (relative
    to the face's parameter box)."""
    box = face.ParameterRange
    close = tol * max(1.0, abs(box[0]), abs(box[1]), abs(box[2]), abs(box[3]))
    segments = []
    for wire in face.Wires:
        loop = []
        for edge in wire.OrderedEdges:
            try:
                found = face.curveOnSurface(edge)
            except Exception:
                found = None
            if found is None or type(found[0]).__name__ not in ("Line2d", "Line2dSegment"):
                return None
            a, b = found[0].value(found[1]), found[0].value(found[2])
            if edge.Orientation == "Reversed":
                a, b = b, a
            loop.append((a.x, a.y, b.x, b.y))
        if not loop or any(abs(loop[k - 1][2] - loop[k][0]) > close or
                           abs(loop[k - 1][3] - loop[k][1]) > close for k in range(len(loop))):
            return None
        segments += loop
    return segments or None


def _distance_to_segment(u, v, u0, v0, u1, v1):
    du, dv = u1 - u0, v1 - v0
    length2 = du * du + dv * dv
    s = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((u - u0) * du + (v - v0) * dv) / length2))
    return math.hypot(u - u0 - s * du, v - v0 - s * dv)
