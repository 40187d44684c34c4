# SPDX-License-Identifier: GPL-3.0-or-later
"""Small 3-vector helpers: numpy's general routines cost microseconds per call on
(3,) arrays, which the per-section loops of the construction call thousands of times."""

import math

import numpy as np


def vec(v):
    """(3,) float array from a FreeCAD.Vector (or any x, y, z object)."""
    return np.array((v.x, v.y, v.z), dtype=float)


def cross(a, b):
    """a x b for (3,) arrays."""
    return np.array((a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]))


def norm(a):
    """Euclidean length of a 1-D array (any length)."""
    return math.sqrt(float(np.dot(a, a)))


def angle(a, b):
    """Angle between (3,) vectors in radians, accurate for small angles."""
    return math.atan2(norm(cross(a, b)), float(a.dot(b)))
