# SPDX-License-Identifier: GPL-3.0-or-later
"""Physics-based free-form deformation: ``dn.ffd(shape, springs, fix, ...)`` (API.md §2).

The shape is embedded in the material of a D-NURBS volume (paper §7.7) that
spans its bounding box. Springs pull material points of the volume toward
targets in space, faces of the lattice and material points are held, and the
volume relaxes to equilibrium (or moves for a given time) under its
thin-plate-under-tension energy generalized to three parameters, measured from
its rest shape; the shape deforms with it (Sederberg-Parry FFD, driven by
forces instead of by moving control points by hand).

Output: a B-rep shape keeps its topology; its faces become B-spline surfaces
and its edges B-spline curves approximating the deformed geometry within
``tolerance`` (_ffd_shape); a deformation that is affine (a translation, for
instance) is applied exactly instead. A ``Mesh.Mesh`` maps vertex by vertex.
"""

import numbers
import time

import numpy as np

from ._ffd_errors import FFDError, FFDFailure
from ._ffd_lattice import FACES, Lattice, deform
from ._ffd_map import DeformationMap

MATERIAL_DEFAULTS = {"mass": 1.0, "damping": 1.0, "tension": (1.0, 1.0, 1.0), "rigidity": (0.1,) * 6}
RELATIVE_TOLERANCE = 1e-4  # default approximation tolerance, of the lattice size
MAX_DEGREE = 3
MIN_TOLERANCE = 1e-7  # mm, OpenCASCADE's Precision::Confusion
ACCEPTED_RESIDUAL = 1e-8  # relative equilibrium residual; round-off stops refinement near 1e-15
AFFINE_TOLERANCE = 1e-10  # of the lattice size: pole displacements this close to affine are applied exactly


def ffd(shape, springs=(), fix=(), lattice=(4, 4, 4), degree=(2, 2, 2), tolerance=None, steps=0, dt=0.01,
        report=None, **material):
    """The shape deformed by a D-NURBS volume under springs and held faces.

    Parameters
    ----------
    shape : Part.Shape (any B-rep: solid, shell, faces, edges) or Mesh.Mesh.
    springs : sequence of (point, target, stiffness): the material point initially
        at ``point`` (world coordinates, inside the volume) is pulled toward
        ``target`` by a spring of that stiffness (eq. 19), relative to the material.
    fix : sequence of lattice face names ("xmin", "xmax", "ymin", "ymax", "zmin",
        "zmax": the control points of that face are held; such a side is not
        padded, so the shape's own extreme there stays exactly) and/or points
        (3,): the material points there are held.
    lattice : control points per direction (x, y, z), each at least degree + 1.
    degree : B-spline degree per direction, 1..3.
    tolerance : largest deviation (mm) of the output's faces and edges from the
        exactly deformed ones, at check points; default 1e-4 of the lattice size.
    steps, dt : 0 (default) for static equilibrium; else the motion from rest
        after ``steps`` implicit steps of ``dt`` (mass and damping then matter).
    report : optional dict, filled with what was done and measured.
    **material : mass, damping (densities, eqs. 12, 14), tension (3 values: s_u,
        s_v, s_w) and rigidity (6: uu, uv, uw, vv, vw, ww), eq. (15); a scalar sets
        every component. Parameters are world lengths over the lattice's largest
        side, so the material does not depend on the shape's size or proportions.

    Returns the deformed shape (same type as the input). Raises FFDError (a
    ValueError) naming the bad argument, FFDFailure when the tolerance cannot be
    met or the deformation folds the material onto itself.
    """
    from .. import solver

    started = time.perf_counter()
    kind = _shape_kind(shape)
    counts, degrees = _lattice_arguments(lattice, degree)
    held_faces, held_points = _fix_arguments(fix)
    mat = _material(solver, material)
    steps, dt = _time_arguments(steps, dt)
    box_min, box_max = _bounds(shape)
    lat = Lattice(box_min, box_max, counts, degrees, held=held_faces)
    springs = _spring_arguments(springs, lat)
    for k, point in enumerate(held_points):
        if lat.outside(point[None, :])[0]:
            raise FFDError("fix: point %d %s lies outside the lattice volume (%s)"
                           % (k + 1, _fmt(point), _box_text(lat)))
    tol = RELATIVE_TOLERANCE * lat.length if tolerance is None else _positive(tolerance, "tolerance")
    if tol < MIN_TOLERANCE:
        raise FFDError("tolerance: %.3g mm is below OpenCASCADE's precision (%.0e mm)" % (tol, MIN_TOLERANCE))
    displacements, solve = deform(lat, solver, mat, springs, held_faces, held_points, steps, dt)
    if solve["residual"] is not None and solve["residual"] > ACCEPTED_RESIDUAL:
        raise FFDFailure("the volume found no equilibrium (residual %.3g); hold a face or add springs"
                         % solve["residual"])
    fmap = DeformationMap(lat, displacements)
    jacobian = _jacobian_range(lat, solver, displacements)
    if jacobian[0] <= 0:
        raise FFDFailure("the deformation folds the material onto itself (the volume's Jacobian "
                         "determinant reaches %.3g); weaken the springs or raise the rigidity" % jacobian[0])
    info = {"lattice": counts, "degree": degrees, "box": [list(map(float, b)) for b in lat.box],
            "tolerance": tol, "solver": solve, "jacobian": jacobian, "affine": False,
            "volume": {"rest_poles": lat.p0, "poles": lat.p0 + displacements, "knots": lat.knots,
                       "degrees": degrees, "corner": lat.corner, "length": lat.length}}
    affine = fmap.affine(AFFINE_TOLERANCE)
    if affine is not None:
        result = _apply_affine(shape, kind, *affine, lat.length)
        info.update(affine=True, deviation=0.0, valid=kind == "mesh" or result.isValid())
    elif kind == "mesh":
        result = _deform_mesh(shape, fmap)
        info.update(deviation=0.0, valid=True)
    else:
        from ._ffd_shape import deform_brep
        result, shape_report = deform_brep(shape, fmap, tol, stretch=jacobian[2])
        info.update(shape_report)
        if not info["valid"] and not info.get("fixed"):
            raise FFDFailure("the deformed shape is not valid (OpenCASCADE's check fails even after "
                             "ShapeFix); deform less sharply or refine the tolerance")
    info["seconds"] = time.perf_counter() - started
    if report is not None:
        report.update(info)
    return result


# --- arguments ----------------------------------------------------------------------

def _shape_kind(shape):
    import Part

    if isinstance(shape, Part.Shape):
        if shape.isNull():
            raise FFDError("shape: the shape is empty (null)")
        return "brep"
    try:
        import Mesh
    except ImportError:
        Mesh = None
    if Mesh is not None and isinstance(shape, Mesh.Mesh):
        if shape.CountPoints == 0:
            raise FFDError("shape: the mesh has no points")
        return "mesh"
    raise FFDError("shape: expected a Part.Shape or a Mesh.Mesh, got %s" % type(shape).__name__)


def _triple(value, name):
    if isinstance(value, numbers.Number):
        value = (value,) * 3
    try:
        values = tuple(value)
    except TypeError:
        raise FFDError("%s: expected three integers (x, y, z), got %r" % (name, value)) from None
    if len(values) != 3 or not all(isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in values):
        raise FFDError("%s: expected three integers (x, y, z), got %r" % (name, value))
    return tuple(int(v) for v in values)


def _lattice_arguments(lattice, degree):
    counts, degrees = _triple(lattice, "lattice"), _triple(degree, "degree")
    for axis, n, p in zip("xyz", counts, degrees):
        if n < 1:
            raise FFDError("lattice: control point counts must be positive, got %d along %s" % (n, axis))
        if not 1 <= p <= MAX_DEGREE:
            raise FFDError("degree: must be 1..%d, got %d along %s" % (MAX_DEGREE, p, axis))
        if n < p + 1:
            raise FFDError("lattice: %d control point(s) along %s cannot carry degree %d (at least %d needed)"
                           % (n, axis, p, p + 1))
    return counts, degrees


def _vector(value, name):
    try:
        v = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise FFDError("%s: expected a point (x, y, z), got %r" % (name, value)) from None
    if v.size != 3:
        raise FFDError("%s: expected a point (x, y, z), got %r" % (name, value))
    if not np.all(np.isfinite(v)):
        raise FFDError("%s: contains NaN or infinite values %s" % (name, _fmt(v)))
    return v


def _positive(value, name):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise FFDError("%s: expected a number, got %r" % (name, value)) from None
    if not (np.isfinite(x) and x > 0):
        raise FFDError("%s: must be a positive number, got %r" % (name, value))
    return x


def _fix_arguments(fix):
    if isinstance(fix, str):
        fix = (fix,)
    faces, points = [], []
    for item in fix:
        if isinstance(item, str):
            if item not in FACES:
                raise FFDError("fix: unknown face %r; use %s" % (item, ", ".join(FACES)))
            if item not in faces:
                faces.append(item)
        else:
            points.append(_vector(item, "fix: point %d" % (len(points) + 1)))
    return tuple(faces), points


def _spring_arguments(springs, lat):
    out = []
    for k, spring in enumerate(springs):
        name = "spring %d" % (k + 1)
        try:
            point, target, stiffness = spring
        except (TypeError, ValueError):
            raise FFDError("%s: expected (point, target, stiffness), got %r" % (name, spring)) from None
        point = _vector(point, name + " point")
        target = _vector(target, name + " target")
        stiffness = _positive(stiffness, name + " stiffness")
        if lat.outside(point[None, :])[0]:
            raise FFDError("%s: point %s lies outside the lattice volume (%s)" % (name, _fmt(point), _box_text(lat)))
        out.append((point, target, stiffness))
    return out


def _material(solver, material):
    unknown = sorted(set(material) - set(MATERIAL_DEFAULTS))
    if unknown:
        raise FFDError("unknown option(s) %s; the material is mass, damping, tension, rigidity"
                       % ", ".join(map(repr, unknown)))
    values = dict(MATERIAL_DEFAULTS, **material)
    mass = _positive(values["mass"], "mass")
    damping = values["damping"]
    densities = {}
    for name, count in (("tension", 3), ("rigidity", 6)):
        raw = values[name]
        vals = np.full(count, float(raw)) if isinstance(raw, numbers.Number) else np.array(raw, dtype=float).ravel()
        if vals.size != count or not np.all(np.isfinite(vals)) or np.any(vals < 0):
            raise FFDError("%s: expected %d non-negative numbers (or one), got %r" % (name, count, raw))
        densities[name] = tuple(vals)
    if not any(densities["tension"]) and not any(densities["rigidity"]):
        raise FFDError("tension and rigidity are all zero: the volume would have no stiffness")
    try:
        return solver.Material(mass=mass, damping=float(damping), tension=densities["tension"],
                               rigidity=densities["rigidity"])
    except ValueError as error:
        raise FFDError(str(error)) from None


def _time_arguments(steps, dt):
    if isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or steps < 0:
        raise FFDError("steps: expected an integer >= 0, got %r" % (steps,))
    return int(steps), _positive(dt, "dt")


def _bounds(shape):
    bb = shape.BoundBox
    return np.array([bb.XMin, bb.YMin, bb.ZMin]), np.array([bb.XMax, bb.YMax, bb.ZMax])


def _fmt(v):
    return "(%s)" % ", ".join("%.6g" % x for x in v)


def _box_text(lat):
    lo, hi = lat.box
    return ", ".join("%s in [%.6g, %.6g]" % (a, lo[d], hi[d]) for d, a in enumerate("xyz"))


# --- the map ------------------------------------------------------------------------

def _jacobian_range(lat, solver, displacements, per_span=3):
    """(smallest, largest) determinant of the map's Jacobian and its largest stretch
    (singular value), sampled on a grid of the volume."""
    volume = solver.Volume(lat.p0 + displacements, np.ones(lat.counts), *lat.knots, *lat.degrees)
    axes = [np.linspace(0.0, lat.extent[d], min(24, per_span * (lat.counts[d] - lat.degrees[d]) + 1))
            for d in range(3)]
    dets, stretch = [], 0.0
    for u in axes[0]:
        for v in axes[1]:
            for w in axes[2]:
                J = volume.derivatives(u, v, w, order=1)[1:4].T / lat.length
                dets.append(np.linalg.det(J))
                stretch = max(stretch, np.linalg.norm(J, 2))
    return float(min(dets)), float(max(dets)), float(stretch)


def _apply_affine(shape, kind, A, b, size, tol=1e-12):
    """The shape under x -> A x + b, exactly (B-splines are affinely invariant)."""
    import FreeCAD

    if np.abs(A - np.eye(3)).max() <= tol:
        A = np.eye(3)
        if np.abs(b).max() <= tol * size:
            return shape.copy()
    if kind == "mesh":
        return _mesh_with_points(shape, _mesh_points(shape) @ A.T + b)
    m = FreeCAD.Matrix(*A[0], b[0], *A[1], b[1], *A[2], b[2], 0, 0, 0, 1)
    rigid = np.abs(A @ A.T - np.eye(3)).max() <= tol and np.linalg.det(A) > 0
    return shape.transformed(m) if rigid else shape.transformGeometry(m)


def _mesh_points(mesh):
    return np.array([[p.x, p.y, p.z] for p in mesh.Topology[0]])


def _deform_mesh(mesh, fmap):
    return _mesh_with_points(mesh, fmap(_mesh_points(mesh)))


def _mesh_with_points(mesh, points):
    import FreeCAD
    import Mesh

    facets = mesh.Topology[1]
    out = Mesh.Mesh()
    out.addFacets(([FreeCAD.Vector(*p) for p in points], facets))
    return out


__all__ = ["ffd", "FFDError", "FFDFailure"]
