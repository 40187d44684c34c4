# SPDX-License-Identifier: GPL-3.0-or-later
"""The C++ evaluator the rolling-ball solvers use for a face's surface.

An elementary surface gets its ``_dnurbs.AnalyticSurface`` (analytic_surface.py),
a Part.BSplineSurface an ``_dnurbs.OrientedBSplineSurface``: the B-spline
evaluator of bspline_native.py with the face's orientation sign.  Both check
themselves against FreeCAD when made; any other surface, or a description that
does not reproduce FreeCAD, has None and stays with the Python path.
"""

from .. import solver
from . import analytic_surface, bspline_native


def describe(surface, sign, analytic=None):
    """AnalyticSurface, OrientedBSplineSurface or None for a FreeCAD surface and
    orientation sign (+1 / -1).  analytic: the surface's AnalyticSurface when the
    caller has it already (None: ask analytic_surface)."""
    if analytic is None:
        analytic = analytic_surface.describe(surface, sign)
    if analytic is not None:
        return analytic
    bspline = bspline_native.describe(surface)
    if bspline is None:
        return None
    return solver._core().OrientedBSplineSurface(bspline, sign)
