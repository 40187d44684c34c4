# SPDX-License-Identifier: GPL-3.0-or-later
"""The generator curves of the paper's cross-section examples (§7.5, Figs. 4-6).

The paper gives the control point counts, degrees and closedness, not the
coordinates; these are chosen to look like its figures:

* Fig. 4: a closed cubic profile of 6 control points (a rounded hexagon of
  radius 2 in the XY plane) swept along an open cubic trajectory of 5 control
  points (rising along z and bending over): 6 x 5 = 30 control points.
* Fig. 5: a torus from two closed cubic curves of 7 control points each (the
  profile a near-circle of radius 1 about (3, 0, 0) in the XZ plane, the
  trajectory a near-circle of radius 1 about the z axis): 7 x 7 = 49.
* Fig. 6: a wine glass from a closed cubic trajectory of 7 control points and
  an open cubic profile of 5 (foot, stem, bowl) in the XZ plane: 5 x 7 = 35.

Every function returns a ``Part.BSplineCurve``. Closed curves are periodic
with uniform knots; open ones clamped.
"""

import math

import FreeCAD
import Part

V = FreeCAD.Vector


def periodic_cubic(points):
    """The periodic uniform cubic B-spline of control points ``points``."""
    curve = Part.BSplineCurve()
    n = len(points)
    curve.buildFromPolesMultsKnots([V(*p) for p in points], [1] * (n + 1), list(range(n + 1)), True, 3)
    return curve


def clamped_cubic(points):
    """The clamped cubic B-spline of control points ``points`` (uniform interior knots)."""
    curve = Part.BSplineCurve()
    n = len(points)
    spans = n - 3
    curve.buildFromPolesMultsKnots([V(*p) for p in points], [4] + [1] * (spans - 1) + [4],
                                   list(range(spans + 1)), False, 3)
    return curve


def near_circle(count, radius, centre, plane="xy"):
    """Control points of a periodic uniform cubic whose knot points lie on the circle:
    they sit on a regular polygon of radius radius * 6 / (4 + 2 cos(2π/count))."""
    rho = radius * 6.0 / (4.0 + 2.0 * math.cos(2.0 * math.pi / count))
    points = []
    for k in range(count):
        a = 2.0 * math.pi * k / count
        c, s = rho * math.cos(a), rho * math.sin(a)
        offset = (c, s, 0.0) if plane == "xy" else (c, 0.0, s)
        points.append(tuple(x + o for x, o in zip(centre, offset)))
    return points


def figure4():
    """(profile, trajectory) of the generalized cylinder of Fig. 4."""
    profile = periodic_cubic(near_circle(6, 2.0, (0.0, 0.0, 0.0), "xy"))
    trajectory = clamped_cubic([(0, 0, 0), (0, 0, 6), (2, 1, 12), (8, 3, 15), (13, 4, 15)])
    return profile, trajectory


def figure5():
    """(profile, trajectory) of the torus of Fig. 5."""
    profile = periodic_cubic(near_circle(7, 1.0, (3.0, 0.0, 0.0), "xz"))
    trajectory = periodic_cubic(near_circle(7, 1.0, (0.0, 0.0, 0.0), "xy"))
    return profile, trajectory


def figure6():
    """(profile, trajectory) of the wine glass of Fig. 6."""
    profile = clamped_cubic([(3.0, 0, 0), (0.2, 0, 0.4), (0.2, 0, 6.0), (4.5, 0, 6.5), (3.0, 0, 12.0)])
    trajectory = periodic_cubic(near_circle(7, 1.0, (0.0, 0.0, 0.0), "xy"))
    return profile, trajectory


FIGURES = {"figure4": ("sweep", figure4), "figure5": ("swing", figure5), "figure6": ("swing", figure6)}
