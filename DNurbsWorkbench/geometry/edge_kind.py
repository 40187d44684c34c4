# SPDX-License-Identifier: GPL-3.0-or-later
"""Convexity and dihedral angle of an edge between two faces.

At a point of the edge with unit tangent T, each face leaves the edge in the
direction m_i = +-(n_i x T) that points into the face.  The interior dihedral
angle is angle(m1, m2); the edge is convex when face 2's outward normal points
away from face 1's interior (m1 . n2 < 0): the material lies inside the wedge.
"""

from dataclasses import dataclass
import math

import numpy as np
import FreeCAD

from .oriented_surface import OrientedSurface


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


def _vec(v):
    return np.array((v.x, v.y, v.z), dtype=float)


def inward_direction(face, surf, point, tangent, probe):
    """Unit tangent of ``face`` at ``point`` perpendicular to ``tangent``, into the face.

    ``probe`` (mm) is the step used to ask the face which side is inside.
    """
    u, v = surf.parameter(point)
    n = surf.normal(u, v)
    m = np.cross(n, tangent)
    m /= np.linalg.norm(m)
    for sign in (1.0, -1.0):
        q = point + sign * probe * m
        uq, vq = surf.parameter(q)
        if face.isPartOfDomain(uq, vq):
            return sign * m, n
    raise ArithmeticError("cannot tell the inside of the face near the edge")


def edge_shape(edge, face1, face2, param, probe=None):
    """EdgeShape of ``edge`` between ``face1`` and ``face2`` at curve parameter ``param``."""
    point = _vec(edge.valueAt(param))
    tangent = _vec(edge.tangentAt(param))
    tangent /= np.linalg.norm(tangent)
    if probe is None:
        probe = max(1e-4, 1e-3 * edge.Length)
    s1, s2 = OrientedSurface(face1), OrientedSurface(face2)
    m1, n1 = inward_direction(face1, s1, point, tangent, probe)
    m2, n2 = inward_direction(face2, s2, point, tangent, probe)
    angle = math.atan2(np.linalg.norm(np.cross(m1, m2)), float(m1.dot(m2)))
    return EdgeShape(point, tangent, m1, m2, n1, n2, bool(m1.dot(n2) < 0.0), angle)
