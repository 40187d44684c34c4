# SPDX-License-Identifier: GPL-3.0-or-later
"""Where a fit starts: the reference sheet and the first correspondences.

The initial D-NURBS surface is a flat net over the data's best-fit plane
(principal axes, the rectangle bounding the projected data), or a net fitted
to a face the user gives. Either way the parameter domain is [0, 1]² with
uniform clamped knots, and the sheet has a size Lu x Lv that sets the
material's aspect scaling (see `thin_plate_material`).
"""

import numpy as np

from .. import solver
from ._fit_input import FitError


class Sheet:
    """The initial surface and what the fit needs to know about its shape.

    model: solver.Surface on [0, 1]²; lengths: (Lu, Lv) its mean side lengths;
    params: (n, 2) first correspondences of the data, or None (project);
    nearest: True when params are the data's nearest points on model (the
    fit then only polishes them instead of searching the whole surface).
    """

    def __init__(self, model, lengths, params=None, frame=None, nearest=False):
        self.model = model
        self.lengths = lengths
        self.params = params
        self.frame = frame
        self.nearest = nearest and params is not None


def uniform_knots(count, degree):
    """Clamped uniform knot vector on [0, 1] for `count` poles."""
    spans = count - degree
    return np.concatenate([np.zeros(degree), np.linspace(0.0, 1.0, spans + 1), np.ones(degree)])


def check_net(poles, degree):
    """(nu, nv), (du, dv) as ints, or FitError."""
    try:
        nu, nv = (int(x) for x in poles)
        du, dv = (int(x) for x in degree)
    except (TypeError, ValueError):
        raise FitError("poles and degree: expected pairs of integers such as (7, 7) and (2, 2)") from None
    for d, n, label in ((du, nu, "u"), (dv, nv, "v")):
        if not 1 <= d <= 5:
            raise FitError("degree: %s degree must be 1 to 5, got %d" % (label, d))
        if n < d + 1:
            raise FitError("poles: %d poles in %s are too few for degree %d (need at least %d)"
                           % (n, label, d, d + 1))
        if n > 200:
            raise FitError("poles: %d poles in %s is more than this fit handles (200)" % (n, label))
    return (nu, nv), (du, dv)


def best_fit_plane(xyz):
    """(centre (3,), e1, e2, normal): principal axes of the data, e1 the widest.

    Signs are fixed so that the result does not depend on the point order:
    the normal's largest component is positive, likewise e1's; e2 = normal x e1.
    """
    centre = xyz.mean(axis=0)
    _, sv, vt = np.linalg.svd(xyz - centre, full_matrices=False)
    e1, normal = vt[0], vt[2]
    if normal[np.argmax(np.abs(normal))] < 0:
        normal = -normal
    if e1[np.argmax(np.abs(e1))] < 0:
        e1 = -e1
    e2 = np.cross(normal, e1)
    return centre, e1, e2, normal


def plane_sheet(xyz, counts, degrees, margin=0.0):
    """A flat net over the smallest rectangle holding the data in their
    best-fit plane, grown by `margin` (a fraction of its sides) on every side.

    The data's first parameters are their projections onto that rectangle.
    """
    centre, e1, e2, normal = best_fit_plane(xyz)
    e1, e2 = _rectangle_axes(np.column_stack([(xyz - centre) @ e1, (xyz - centre) @ e2]), e1, e2, normal)
    a = (xyz - centre) @ e1
    b = (xyz - centre) @ e2
    lo, hi = np.array([a.min(), b.min()]), np.array([a.max(), b.max()])
    size = hi - lo
    if min(size) <= 1e-12 * max(size):
        raise FitError("points: the data have no extent across their best-fit line")
    lo, hi = lo - margin * size, hi + margin * size
    size = hi - lo
    ku, kv = (uniform_knots(n, d) for n, d in zip(counts, degrees))
    # Greville abscissae put the poles of a flat, uniformly parametrized net.
    gu, gv = greville(ku, degrees[0], counts[0]), greville(kv, degrees[1], counts[1])
    corner = centre + lo[0] * e1 + lo[1] * e2
    poles = (corner + size[0] * gu[:, None, None] * e1 + size[1] * gv[None, :, None] * e2)
    model = solver.Surface(poles, np.ones(counts), ku, kv, degrees[0], degrees[1])
    params = np.column_stack([(a - lo[0]) / size[0], (b - lo[1]) / size[1]])
    # On a flat rectangle holding every projection the projections are the nearest points.
    return Sheet(model, (float(size[0]), float(size[1])), np.clip(params, 0.0, 1.0),
                 frame=(centre, e1, e2, normal), nearest=True)


def _rectangle_axes(ab, e1, e2, normal):
    """In-plane axes of the smallest-area rectangle around the projected data
    ab (n, 2): one side lies along an edge of their convex hull (rotating
    calipers). The principal axes would waste the corners of, say, a square
    scan whose principal directions are arbitrary. Signs as in best_fit_plane."""
    from scipy.spatial import ConvexHull, QhullError
    try:
        hull = ab[ConvexHull(ab).vertices]
    except (QhullError, ValueError):
        return e1, e2
    edges = np.diff(np.vstack([hull, hull[:1]]), axis=0)
    angles = np.unique(np.mod(np.arctan2(edges[:, 1], edges[:, 0]), np.pi / 2))
    best, best_area = 0.0, np.inf
    for t in angles:
        c, s = np.cos(t), np.sin(t)
        x = hull @ np.array([c, s])
        y = hull @ np.array([-s, c])
        area = np.ptp(x) * np.ptp(y)
        if area < best_area * (1 - 1e-12):
            best, best_area = t, area
    c, s = np.cos(best), np.sin(best)
    f1, f2 = c * e1 + s * e2, -s * e1 + c * e2
    if np.ptp(ab @ np.array([-s, c])) > np.ptp(ab @ np.array([c, s])):
        f1, f2 = f2, -f1  # the first axis along the longer side
    if f1[np.argmax(np.abs(f1))] < 0:
        f1 = -f1
    return f1, np.cross(normal, f1)


def greville(knots, degree, count):
    return np.array([knots[i + 1:i + degree + 1].mean() for i in range(count)])


def face_sheet(face, counts, degrees, samples=None):
    """A net of the requested size fitted (least squares) to a face's surface.

    The face's parameter rectangle maps linearly onto [0, 1]²; trimming is
    ignored (the whole underlying rectangle is used).
    """
    surface, (u0, u1, v0, v1) = _surface_and_range(face)
    mu, mv = samples or (max(4 * counts[0], 25), max(4 * counts[1], 25))
    su, sv = np.linspace(0.0, 1.0, mu), np.linspace(0.0, 1.0, mv)
    grid = np.array([[_value(surface, u0 + a * (u1 - u0), v0 + b * (v1 - v0)) for b in sv] for a in su])
    if not np.all(np.isfinite(grid)):
        raise FitError("initial: the face cannot be evaluated over its parameter range")
    ku, kv = (uniform_knots(n, d) for n, d in zip(counts, degrees))
    Bu, Bv = collocation_1d(ku, degrees[0], counts[0], su), collocation_1d(kv, degrees[1], counts[1], sv)
    # Tensor least squares: poles = Bu⁺ grid Bv⁺ᵀ for each coordinate.
    pu, pv = np.linalg.pinv(Bu), np.linalg.pinv(Bv)
    poles = np.einsum("ia,abk,jb->ijk", pu, grid, pv)
    model = solver.Surface(poles, np.ones(counts), ku, kv, degrees[0], degrees[1])
    lu = np.mean(np.linalg.norm(np.diff(grid, axis=0), axis=2).sum(axis=0))
    lv = np.mean(np.linalg.norm(np.diff(grid, axis=1), axis=2).sum(axis=1))
    if not (lu > 0 and lv > 0):
        raise FitError("initial: the face is degenerate (zero length along one parameter)")
    return Sheet(model, (float(lu), float(lv)))


def collocation_1d(knots, degree, count, params):
    """(len(params), count) dense values of the B-spline basis at params."""
    from scipy.interpolate import BSpline
    B = BSpline.design_matrix(np.asarray(params, float), np.asarray(knots, float), degree).toarray()
    return B[:, :count]


def _surface_and_range(face):
    if hasattr(face, "Surface") and hasattr(face, "ParameterRange"):
        return face.Surface, tuple(face.ParameterRange)
    if hasattr(face, "bounds") and hasattr(face, "value"):
        bounds = tuple(face.bounds())
        if not all(np.isfinite(bounds)):
            raise FitError("initial: the surface is unbounded; give a face instead")
        return face, bounds
    raise FitError("initial: expected a Part.Face or a bounded Part surface, got %s" % type(face).__name__)


def _value(surface, u, v):
    p = surface.value(u, v)
    return (p.x, p.y, p.z)


def thin_plate_material(lengths, tension=0.0, rigidity=1.0):
    """Eq. (15) densities on [0, 1]² that give the geometric energy of the sheet.

    With x = Lu u, y = Lv v measured in units where the sheet has unit area,
    ½∫ β(|s_xx|² + 2|s_xy|² + |s_yy|²) + α(|s_x|² + |s_y|²) dx dy becomes
    eq. (15) with β11 = β (Lv/Lu)², β12 = 2β, β22 = β (Lu/Lv)², α11 = α Lv/Lu,
    α22 = α Lu/Lv. So the fit does not depend on the data's scale or on how
    long the sheet is, and the spring constant c is a pure number.
    """
    lu, lv = lengths
    r = lv / lu
    return solver.Material(mass=1.0, damping=1.0, tension=(tension * r, tension / r),
                           rigidity=(rigidity * r * r, 2.0 * rigidity, rigidity / (r * r)))
