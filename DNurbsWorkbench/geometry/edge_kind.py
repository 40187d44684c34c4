# SPDX-License-Identifier: GPL-3.0-or-later
"""Convexity and dihedral angle of an edge between two faces.

At a point of the edge with unit tangent T, each face leaves the edge in the
direction m_i = +-(n_i x T) that points into the face.  The interior dihedral
angle is angle(m1, m2); the edge is convex when face 2's outward normal points
away from face 1's interior (m1 . n2 < 0): the material lies inside the wedge.
"""

from dataclasses import dataclass

import numpy as np

from .oriented_surface import OrientedSurface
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


def on_face(face, edge, param):
    """(u, v) of the edge's point at ``param`` from its curve on ``face`` (exact, and
    far cheaper than projecting onto a B-spline face), None if it has none."""
    try:
        found = face.curveOnSurface(edge)
    except Exception:
        return None
    if found is None:
        return None
    curve = found[0]
    # the curve on the face shares the edge's parameter range
    p = curve.value(param)
    return p.x, p.y


def edge_shape(edge, face1, face2, param):
    """EdgeShape of ``edge`` between ``face1`` and ``face2`` at curve parameter ``param``."""
    point = vec(edge.valueAt(param))
    tangent = vec(edge.tangentAt(param))
    tangent /= norm(tangent)
    s1, s2 = OrientedSurface(face1), OrientedSurface(face2)
    m1, n1 = inward_direction(face1, s1, point, tangent, face_orientation_of(face1, edge),
                              on_face(face1, edge, param))
    m2, n2 = inward_direction(face2, s2, point, tangent, face_orientation_of(face2, edge),
                              on_face(face2, edge, param))
    return EdgeShape(point, tangent, m1, m2, n1, n2, bool(m1.dot(n2) < 0.0), angle(m1, m2))
