# SPDX-License-Identifier: GPL-3.0-or-later
"""Convexity and dihedral angle of an edge between two faces.

At a point of the edge with unit tangent T, each face leaves the edge in the
direction m_i = +-(n_i x T) that points into the face.  The interior dihedral
angle is angle(m1, m2); the edge is convex when face 2's outward normal points
away from face 1's interior (m1 . n2 < 0): the material lies inside the wedge.
"""

from dataclasses import dataclass

import numpy as np

from .call_cache import oriented
from .vec3 import vec, cross, norm, angle


@dataclass
class EdgeShape:
    """Local shape of the edge at one point; vectors (3,)."""
    point: np.ndarray
    tangent: np.ndarray
    m1: np.ndarray
    m2: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    convex: bool
    angle: float            # interior dihedral angle, radians, in (0, pi)



def face_orientation_of(face, edge):
    """+1 or -1: the orientation of ``edge`` as it bounds ``face``."""
    for candidate in face.Edges:
        if candidate.isSame(edge):
            return -1.0 if candidate.Orientation == "Reversed" else 1.0
    raise ValueError("edge does not bound the face")


def inward_direction(face, surf, point, tangent, orientation, uv=None):
    """Unit tangent of ``face`` at ``point`` perpendicular to the edge, into the face.

    A face lies on the left of its boundary edges walked in their orientation in
    the face, seen from the outward normal: m = n x (orientation * tangent).
    uv : the point's face parameters when known (from the edge's curve on the face).
    """
    u, v = uv if uv is not None else surf.parameter(point)
    n = surf.normal(u, v)
    m = cross(n, orientation * tangent)
    return m / norm(m), n


def curve_on(face, edge):
    """The edge's curve on ``face`` (Part.Geom2d curve, sharing the edge's parameter
    range), None if it has none."""
    try:
        found = face.curveOnSurface(edge)
    except Exception:
        return None
    return None if found is None else found[0]


def on_face(face, edge, param):
    """(u, v) of the edge's point at ``param`` from its curve on ``face`` (exact, and
    far cheaper than projecting onto a B-spline face), None if it has none."""
    return _uv_at(curve_on(face, edge), param)


def _uv_at(curve, param):
    if curve is None:
        return None
    p = curve.value(param)
    return p.x, p.y


class EdgeSides:
    """The two faces along ``edge`` with what ``edge_shape`` asks of each: the oriented
    surface, the edge's orientation in the face and its curve on the face, looked up
    once (an edge's shape is asked at several points: five checks, the spine, its
    first guesses, the end vertices).

    s1, s2 : OrientedSurface of face1, face2 when the caller has them already.
    """

    def __init__(self, edge, face1, face2, s1=None, s2=None):
        self.edge = edge
        self.faces = (face1, face2)
        self.surfaces = (s1 or oriented(face1), s2 or oriented(face2))
        self.orientations = (face_orientation_of(face1, edge), face_orientation_of(face2, edge))
        self.curves = (curve_on(face1, edge), curve_on(face2, edge))

    def inward(self, k, point, tangent, param):
        """(m, n) of face k (0 or 1) at the edge point ``point`` of parameter ``param``
        with unit ``tangent``: ``inward_direction`` there."""
        return inward_direction(self.faces[k], self.surfaces[k], point, tangent,
                                self.orientations[k], _uv_at(self.curves[k], param))

    def at(self, param):
        """EdgeShape at edge curve parameter ``param``."""
        edge = self.edge
        point = vec(edge.valueAt(param))
        tangent = vec(edge.tangentAt(param))
        tangent /= norm(tangent)
        m1, n1 = self.inward(0, point, tangent, param)
        m2, n2 = self.inward(1, point, tangent, param)
        return EdgeShape(point, tangent, m1, m2, n1, n2, bool(m1.dot(n2) < 0.0),
                         angle(m1, m2))


def edge_shape(edge, face1, face2, param):
    """EdgeShape of ``edge`` between ``face1`` and ``face2`` at curve parameter ``param``."""
    return EdgeSides(edge, face1, face2).at(param)
