# SPDX-License-Identifier: GPL-3.0-or-later
"""The C++ evaluator (``_dnurbs.AnalyticSurface``) of a face's elementary surface.

Plane, Cylinder, Cone, Sphere and Toroid are described to the core by an origin O,
unit axes X, Y, Z, the radii or the cone's semi-angle, and the face's orientation
sign (solver_cpp/include/dnurbs/analytic_surface.hpp has OCCT's parametrizations).
FreeCAD 0.20 shows neither the X nor the Y axis of these surfaces, and a mirrored
solid's frames are left-handed, so the frame is read off the surface itself: every
kind but the plane turns a meridian (rho(v), h(v)) round Z,

    S(0, v0) = O + rho X + h Z,   S_u(0, v0) = rho Y,   S_uu(0, v0) = -rho X,

and S_v(0, v0) gives Z.  The description is then checked against FreeCAD at a
point off the frame's own; a surface it does not reproduce stays with the Python
path (None), so the C++ path is never wrong, at worst unused.
"""

import math

from . import call_cache
from .. import solver

KINDS = ("Plane", "Cylinder", "Cone", "Sphere", "Toroid")

# |C++ - FreeCAD| allowed at the check point, relative to max(1, |S|): the two
# agree to round-off (1e-15) when the description is right
_CHECK_TOL = 1e-10
_CHECK_UV = (0.7, 0.3)


def _xyz(v):
    return (v.x, v.y, v.z)


def _meridian(surface, kind):
    """(v0, rho(v0), h(v0), radius, second) for the frame read at (0, v0)."""
    if kind in ("Cylinder", "Sphere"):
        return 0.0, surface.Radius, 0.0, surface.Radius, 0.0
    if kind == "Toroid":
        big, small = surface.MajorRadius, surface.MinorRadius
        return 0.0, big + small, 0.0, big, small
    # Cone: at v = 0 the circle of radius R, which is the apex when R = 0
    radius, angle = surface.Radius, surface.SemiAngle
    v0 = 0.0 if radius > 1e-9 else 1.0
    return v0, radius + v0 * math.sin(angle), v0 * math.cos(angle), radius, angle


def _frame(surface, kind):
    """(origin, X, Y, Z, radius, second) as tuples and floats."""
    if kind == "Plane":
        o, x, y = surface.value(0, 0), surface.getDN(0, 0, 1, 0), surface.getDN(0, 0, 0, 1)
        return _xyz(o), _xyz(x), _xyz(y), _xyz(x.cross(y)), 0.0, 0.0
    v0, rho, h, radius, second = _meridian(surface, kind)
    x = surface.getDN(0, v0, 2, 0) * (-1.0 / rho)
    y = surface.getDN(0, v0, 1, 0) * (1.0 / rho)
    sv = surface.getDN(0, v0, 0, 1)
    if kind == "Cylinder":
        z = sv
    elif kind == "Cone":
        z = (sv - x * math.sin(second)) * (1.0 / math.cos(second))
    elif kind == "Sphere":
        z = sv * (1.0 / radius)
    else:
        z = sv * (1.0 / second)
    o = surface.value(0, v0) - x * rho - z * h
    return _xyz(o), _xyz(x), _xyz(y), _xyz(z), radius, second


def _agrees(native, surface):
    u, v = _CHECK_UV
    ours = native.derivatives(u, v)
    theirs = [surface.value(u, v)] + [surface.getDN(u, v, i, j) for i, j in
                                      ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))]
    scale = _CHECK_TOL * max(1.0, surface.value(u, v).Length)
    return all(abs(ours[k][i] - theirs[k][i]) <= scale for k in range(6) for i in range(3))


def describe(surface, sign):
    """``_dnurbs.AnalyticSurface`` for a FreeCAD surface and orientation sign (+1 /
    -1), or None: another surface type, the solver not built, or a description that
    does not reproduce FreeCAD's evaluation."""
    kind = type(surface).__name__
    if kind not in KINDS or not solver.available():
        return None
    try:
        frame = _frame(surface, kind)
    except (ValueError, ZeroDivisionError, ArithmeticError):
        return None
    # the frame, radii and sign define the surface: within one rounding the faces
    # the contacts, the end cuts and the seam check describe share one evaluator
    return call_cache.per_key("analytic", (kind, frame, sign),
                              lambda: _checked(kind, frame, sign, surface))


def _checked(kind, frame, sign, surface):
    o, x, y, z, radius, second = frame
    try:
        native = solver._core().AnalyticSurface(kind, o, x, y, z, radius, second, sign)
    except (ValueError, ZeroDivisionError, ArithmeticError):
        return None
    return native if _agrees(native, surface) else None
