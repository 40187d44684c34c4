# SPDX-License-Identifier: GPL-3.0-or-later
"""``dn.morph``: 2D shape metamorphosis with a constrained D-NURBS surface (paper section 7.6).

The shapes (closed planar curves with corresponding parametrizations) become the rows of
a skinned D-NURBS generalized cylinder whose u direction is the blend parameter t; the
intermediate shape at t is the exact iso-curve u = t (``Morph.section``). The surface
minimises the internal energy of eq. (15) under linear constraints (``_morph_net``):
high tension across (alpha11) gives the linear blend, rigidity across (beta11) with
``preserve_rotation`` a helical surface whose sections rotate instead of shrinking.
See docs/morphing.md.
"""

from dataclasses import dataclass, field

import numpy as np

from .. import convert
from . import _morph_net as net
from ._morph_compat import compatible
from ._morph_errors import MorphError
from ._morph_loop import profile_loop, reversed_loop, shifted
from ._morph_plane import (Frame, check_parallel, fitted_plane, in_plane_axes,
                           polygon_area_centroid, procrustes_angle)

CORRESPONDENCE_SAMPLES = 720  # corresponding parameters for the rotation and centroids


@dataclass
class Morph:
    """The result of ``morph``.

    surface    Part.BSplineSurface, u in [0, 1] the blend parameter, v around the shapes
    model      the relaxed solver.Surface in frame coordinates
    frame      ``_morph_plane.Frame`` (x, y in the shapes' plane, z the blend axis)
    coplanar   True when the inputs share one plane: the surface is lifted along the
               normal by ``height`` (z = height * t) and sections are moved back into it
    times      (K,) the blend parameter of each input shape
    angles     (K - 1,) degrees turned from shape k to k + 1 (estimated or given)
    report     dict: what was done (compatibility, deviations, reversed shapes, solver)
    """

    surface: object
    model: object
    frame: Frame
    coplanar: bool
    times: np.ndarray
    angles: np.ndarray
    report: dict = field(default_factory=dict)

    def section_curve(self, t):
        """The intermediate shape at t in [0, 1] as a periodic Part.BSplineCurve."""
        t = _blend_parameter(t)
        m = self.model
        nu, nv = m.counts
        N = net.u_basis(_solver(), m.knots_u, m.degree_u, t)
        P, w = m.poles, m.weights
        # The iso-curve's homogeneous poles are the u-combinations of the rows'.
        W = N @ w                                     # (nv,)
        Q = np.einsum("i,ij,ijc->jc", N, w, P) / W[:, None]
        if self.coplanar:
            Q[:, 2] = 0.0  # every pole has the section's height: move it back into the plane
        return convert.make_bspline_curve(self.frame.world(Q), W, m.knots_v, m.degree_v,
                                          periodic=True)

    def section(self, t):
        """The intermediate shape at t in [0, 1]: a closed planar Part.Edge."""
        return self.section_curve(t).toShape()


def _blend_parameter(t):
    try:
        t = float(t)
    except (TypeError, ValueError):
        raise MorphError(f"t must be a number in [0, 1], got {t!r}") from None
    if not 0.0 <= t <= 1.0:
        raise MorphError(f"t must lie in [0, 1], got {t:g}")
    return t


def _solver():
    from ..features._solver import require_solver
    return require_solver()


def morph(shape_a, shape_b, *more_shapes, tension=(1000.0, 0.0), rigidity=(0.0, 0.0, 0.0),
          preserve_rotation=False, rotation=None, offset=0.0, times=None, height=None,
          rows=None, parametrization="edges", tolerance=None, max_poles=400,
          rotation_constraint="arc", names=None):
    """Morph between closed planar shapes with a constrained D-NURBS surface.

    Parameters
    ----------
    shape_a, shape_b, *more_shapes : Part.Edge, Part.Wire, Part.Face or a shape with one
        closed wire (a sketch's Shape). All planar, in one plane or in parallel planes.
        Correspondence is by parameter: a single edge's own (mapped to [0, 1]), or equal
        shares per edge of a wire (``parametrization="length"``: shares by length).
    tension : (alpha11, alpha22)        eq. (15); alpha11 = 1000 alone: the linear blend
    rigidity : (beta11, beta12, beta22) eq. (15)
    preserve_rotation : bool            helical blend that rotates instead of shrinking
    rotation_constraint : "arc" (the inner rows of each helical segment are held on the
        rotated blend: rotated copies turn rigidly) or "radial" (only their distance from
        the axis is held; the internal energy places them along the arc)
    rotation : degrees counter-clockwise about the frame's normal (``report["normal"]``:
        towards the later shapes, or making shape_a counter-clockwise when the shapes are
        coplanar), one value or one per pair of consecutive shapes, overriding the
        least-squares (Procrustes) estimate from the correspondence
    offset : fraction of the period by which each later shape's parametrization is
        shifted (cyclic; one value, or one per later shape): new(v) = old(v + offset)
    times : (K,) blend parameter of each shape, increasing from 0 to 1 (default: even
        for coplanar shapes, by height for shapes in parallel planes)
    height : mm the surface is lifted along the normal for coplanar shapes (default:
        their size)
    rows : control rows along u of the free blend (default 2K - 1; the paper's 3 for two)
    tolerance : mm allowed for re-approximating shapes whose weights cannot be made
        compatible exactly (default 1e-5 of the size); ``max_poles`` caps that fit
    names : how error messages call the shapes (default "shape_a", "shape 2", ..., "shape_b")

    Returns a ``Morph`` (``.surface``, ``.section(t)``, ``.report``).
    """
    solver = _solver()
    shapes = [shape_a, shape_b] + list(more_shapes)
    K = len(shapes)
    if names is None:
        names = ["shape_a"] + [f"shape {k + 2}" for k in range(K - 2)] + ["shape_b"]
    elif len(names) != K:
        raise MorphError(f"names: one name per shape ({K}), got {len(names)}")
    material = _material(solver, tension, rigidity, preserve_rotation)
    loops = [profile_loop(s, n, parametrization) for s, n in zip(shapes, names)]
    loops = [loops[0]] + [shifted(l, s) for l, s in zip(loops[1:], _per_pair(offset, K, "offset"))]
    planes = [fitted_plane(l, n) for l, n in zip(loops, names)]
    for (_, normal, _), name in zip(planes[1:], names[1:]):
        check_parallel(planes[0][1], normal, names[0], name)
    size = max(p[2] for p in planes)
    frame, heights, coplanar = _frame(loops, planes, size)
    loops, flipped = _same_orientation(loops, frame)
    if tolerance is None:
        tolerance = 1e-5 * size
    loops, deviations, method = compatible(loops, names, float(tolerance), int(max_poles))
    times, heights = _times(times, heights, coplanar, K, size if height is None else height)
    blend = _blend(loops, frame, heights, times)
    estimated = blend.angles.copy()
    if rotation is not None:
        blend.angles = np.radians(np.array(_per_pair(rotation, K, "rotation"), float))
    if preserve_rotation:
        net_setup = net.helical_net(blend, rotation_constraint)
    else:
        net_setup = net.energy_net(solver, blend, 2 * K - 1 if rows is None else int(rows))
    model, outcome = net.solve(solver, blend, *net_setup, material)
    if not outcome["converged"]:
        raise MorphError(f"the D-NURBS surface found no equilibrium (residual "
                         f"{outcome['residual']:.3g})")
    P = frame.world(model.poles.reshape(-1, 3)).reshape(model.poles.shape)
    surface = convert.make_bspline_surface(P, model.weights, model.knots_u, model.knots_v,
                                           model.degree_u, model.degree_v, False, True)
    report = {"compatibility": method, "deviations": deviations, "poles_v": loops[0].count,
              "degree_v": loops[0].degree, "rows": model.counts[0], "reversed": flipped,
              "estimated_angles": list(np.degrees(estimated)), "heights": list(heights),
              "normal": list(frame.axes[2]),
              "solver": dict(outcome)}
    return Morph(surface, model, frame, coplanar, times, np.degrees(blend.angles), report)


def _material(solver, tension, rigidity, preserve_rotation):
    tension = _values(tension, 2, "tension (alpha11, alpha22)")
    rigidity = _values(rigidity, 3, "rigidity (beta11, beta12, beta22)")
    if not preserve_rotation and tension[0] <= 0 and rigidity[0] <= 0:
        raise MorphError("tension alpha11 or rigidity beta11 must be > 0: the blend direction "
                         "u needs stiffness for the surface to have an equilibrium")
    return solver.Material(mass=1.0, damping=1.0, tension=tension, rigidity=rigidity)


def _values(value, count, name):
    try:
        values = [float(x) for x in value]
    except (TypeError, ValueError):
        raise MorphError(f"{name} must be {count} numbers, got {value!r}") from None
    if len(values) != count or not all(np.isfinite(values)) or min(values) < 0:
        raise MorphError(f"{name} must be {count} finite numbers >= 0, got {value!r}")
    return tuple(values)


def _per_pair(value, K, name):
    """One value per later shape (K - 1) from a scalar or a sequence."""
    if np.isscalar(value):
        return [float(value)] * (K - 1)
    values = [float(x) for x in value]
    if len(values) != K - 1:
        raise MorphError(f"{name} needs one value per later shape ({K - 1}), got {len(values)}")
    return values


def _frame(loops, planes, size):
    """(Frame, heights (K,), coplanar): origin at shape a's centroid in its plane, the
    normal pointing towards the later shapes (or making shape a counter-clockwise)."""
    centre, normal, _ = planes[0]
    heights = np.array([(p[0] - centre) @ normal for p in planes])
    tolerance = 1e-7 * max(size, 1.0)
    coplanar = bool(np.all(np.abs(heights) <= tolerance))
    if coplanar:
        frame = Frame(centre, in_plane_axes(normal))
        area, _ = polygon_area_centroid(_xy(loops[0], frame))
        if area < 0:
            normal = -normal
    elif heights[-1] < 0:
        normal = -normal
    frame = Frame(centre, in_plane_axes(normal))
    _, c = polygon_area_centroid(_xy(loops[0], frame))
    frame = Frame(frame.world([[c[0], c[1], 0.0]])[0], frame.axes)
    heights = np.array([(p[0] - frame.origin) @ normal for p in planes])
    if coplanar:
        heights[:] = 0.0
    elif np.any(np.diff(heights) <= tolerance):
        raise MorphError("the shapes must lie in one plane, or in distinct parallel planes in "
                         f"the order given (heights along the normal: "
                         f"{', '.join(f'{h:.4g}' for h in heights)} mm)")
    return frame, heights, coplanar


def _xy(loop, frame, params=None):
    if params is None:
        params = np.arange(CORRESPONDENCE_SAMPLES) / CORRESPONDENCE_SAMPLES
    return frame.local(loop.values(params))[:, :2]


def _same_orientation(loops, frame):
    """Reverse the shapes that run the other way round from shape a (about the normal)."""
    sign = np.sign(polygon_area_centroid(_xy(loops[0], frame))[0])
    out, flipped = [loops[0]], [False]
    for loop in loops[1:]:
        reverse = np.sign(polygon_area_centroid(_xy(loop, frame))[0]) != sign
        out.append(reversed_loop(loop) if reverse else loop)
        flipped.append(bool(reverse))
    return out, flipped


def _times(times, heights, coplanar, K, height):
    if times is None:
        times = (np.linspace(0.0, 1.0, K) if coplanar
                 else (heights - heights[0]) / (heights[-1] - heights[0]))
    else:
        times = np.array([float(t) for t in times])
        if len(times) != K or times[0] != 0.0 or times[-1] != 1.0 or np.any(np.diff(times) <= 0):
            raise MorphError(f"times must be {K} increasing values from 0 to 1, got "
                             f"{list(times)}")
        if not coplanar:
            affine = heights[0] + times * (heights[-1] - heights[0])
            if np.abs(affine - heights).max() > 1e-7 * max(abs(heights[-1]), 1.0):
                raise MorphError("times must match the heights of the shapes' planes "
                                 "(leave them out for shapes in parallel planes)")
    if coplanar:
        height = float(height)
        if not height > 0:
            raise MorphError(f"height must be > 0, got {height:g}")
        heights = times * height
    return times, heights


def _blend(loops, frame, heights, times):
    """The compatible loops in frame coordinates, with centroids and estimated angles."""
    poles = np.array([frame.local(l.poles) for l in loops])
    poles[:, :, 2] = np.asarray(heights)[:, None]  # planar: the poles lie in the plane
    xy = [_xy(l, frame) for l in loops]
    centroids = np.array([polygon_area_centroid(p)[1] for p in xy])
    angles = np.array([procrustes_angle(xy[k] - centroids[k], xy[k + 1] - centroids[k + 1])
                       for k in range(len(loops) - 1)])
    w = loops[0].weights / loops[0].weights[0]
    return net.Blend(poles, w, loops[0].knots, loops[0].degree, np.asarray(times, float),
                     np.asarray(heights, float), centroids, angles)
