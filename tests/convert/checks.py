# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared helpers for the conversion tests: sample curves and comparisons."""

import math

import numpy as np

from .support import convert  # noqa: F401  (FreeCAD is on sys.path after this)

import FreeCAD
import Part

from . import reference_nurbs as ref

V = FreeCAD.Vector
TOL = 1e-12  # relative to the model size


def size_of(poles):
    """Model size for relative tolerances: largest |coordinate|, at least 1."""
    return max(1.0, float(np.max(np.abs(np.asarray(poles)))))


def xyz(vector):
    return np.array([vector.x, vector.y, vector.z])


def ring_poles(n, radius=2.0, lift=0.3, center=(0.5, -1.0, 2.0)):
    """n poles around a wavy ring: shape (n, 3)."""
    angles = 2.0 * math.pi * np.arange(n) / n
    return np.column_stack([center[0] + radius * np.cos(angles) * (1 + 0.2 * np.sin(3 * angles)),
                            center[1] + radius * np.sin(angles),
                            center[2] + lift * np.arange(n) ** 1.3])


def wavy_weights(n):
    """Clearly non-constant positive weights: shape (n,)."""
    return 0.6 + 0.5 * np.abs(np.sin(1.7 * np.arange(n) + 0.4))


def occt_curve(poles, weights, knots, mults, degree, periodic):
    """Part.BSplineCurve built straight through FreeCAD's API (not the code
    under test)."""
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots([V(*p) for p in poles], list(mults), list(knots),
                                   periodic, degree, list(weights))
    return curve


def curve_sample_deviation(arrays, value, params):
    """Largest |reference(u) - value(u)| over params."""
    return max(np.linalg.norm(ref.curve_point(arrays, u) - xyz(value(u))) for u in params)


def surface_sample_deviation(arrays, value, params_u, params_v):
    """Largest |reference(u, v) - value(u, v)| over the grid."""
    return max(np.linalg.norm(ref.surface_point(arrays, u, v) - xyz(value(u, v)))
               for u in params_u for v in params_v)


def conic_parameter(conic, point):
    """Angle (or hyperbolic parameter) of a point on a 3D circle/ellipse/
    hyperbola, from the conic's own frame attributes."""
    d = point - xyz(conic.Center)
    x_axis = xyz(conic.XAxis)
    y_axis = xyz(conic.YAxis)
    if isinstance(conic, Part.Circle):
        a = b = conic.Radius
    else:
        a, b = conic.MajorRadius, conic.MinorRadius
    x, y = d @ x_axis / a, d @ y_axis / b
    if isinstance(conic, Part.Hyperbola):
        return math.asinh(y)
    return math.atan2(y, x)


def unwrap_near(angle, target):
    """angle + 2 pi k closest to target."""
    return angle + 2.0 * math.pi * round((target - angle) / (2.0 * math.pi))
