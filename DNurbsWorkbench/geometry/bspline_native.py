# SPDX-License-Identifier: GPL-3.0-or-later
"""The C++ evaluator (``_dnurbs.BSplineSurface``) of a face's B-spline surface.

The poles, weights, knots and multiplicities are read off the Part.BSplineSurface
as they are (OpenCASCADE's pole numbering, periodic or not, rational or not;
solver_cpp/include/dnurbs/bspline_surface.hpp).  The description is then checked
against FreeCAD at a point inside the surface's bounds; a surface it does not
reproduce (or a periodic one of a degree above the core's limit) stays with the Python path
(None), so the C++ path is never wrong, at worst unused.
"""

import Part

from .. import solver

# |C++ - FreeCAD| allowed at the check point, relative to max(1, |S|): the two
# agree to round-off (1e-15) when the description is right
_CHECK_TOL = 1e-10
_CHECK_AT = (0.37, 0.61)   # fractions of the bounds: off every knot of a uniform net


def _agrees(native, surface):
    """Value and first derivatives at one point agree with FreeCAD's: a misread
    knot, multiplicity, pole or weight shows in them."""
    u0, u1, v0, v1 = surface.bounds()
    u, v = u0 + _CHECK_AT[0] * (u1 - u0), v0 + _CHECK_AT[1] * (v1 - v0)
    ours = native.derivatives(u, v)
    point = surface.value(u, v)
    scale = _CHECK_TOL * max(1.0, point.Length)
    for row, theirs in zip(ours, (point, surface.getDN(u, v, 1, 0), surface.getDN(u, v, 0, 1))):
        tol = scale * max(1.0, theirs.Length)
        if abs(row[0] - theirs.x) > tol or abs(row[1] - theirs.y) > tol or abs(row[2] - theirs.z) > tol:
            return False
    return True


def describe(surface):
    """``_dnurbs.BSplineSurface`` for a Part.BSplineSurface, or None: another
    surface type, a periodic direction of degree above 5, the solver not built, or a
    description that does not reproduce FreeCAD's evaluation."""
    if not isinstance(surface, Part.BSplineSurface) or not solver.available():
        return None
    try:
        native = solver._core().BSplineSurface(
            surface.getPolesAndWeights(), surface.getUKnots(), surface.getUMultiplicities(),
            surface.getVKnots(), surface.getVMultiplicities(), surface.UDegree, surface.VDegree,
            surface.isUPeriodic(), surface.isVPeriodic())
    except (ValueError, ArithmeticError):
        return None
    return native if _agrees(native, surface) else None
