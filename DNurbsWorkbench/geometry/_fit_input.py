# SPDX-License-Identifier: GPL-3.0-or-later
"""Data points for surface fitting: whatever the user has, as one (n, 3) array.

Accepted: an (n, 3) array or nested list, a list of ``FreeCAD.Vector`` (or of
objects with x, y, z), a ``Points.Points`` kernel, a ``Mesh.Mesh`` (its
vertices), a ``Part.Shape`` (its vertices), or a document object holding one of
these (``Points``, ``Mesh`` or ``Shape`` property). Kernels read from a
document object already carry its placement: the points come out placed.
"""

import numpy as np


class FitError(ValueError):
    """Input that no surface fit can use; the message names the problem."""


def as_points(points, name="points"):
    """The data as a float (n, 3) array, checked for use by a fit."""
    xyz = _coordinates(points, name)
    check_points(xyz, name)
    return xyz


def check_points(xyz, name="points"):
    """Raise FitError unless xyz (n, 3) spans a surface: >= 3 finite, non-collinear points."""
    n = xyz.shape[0]
    if n < 3:
        raise FitError("%s: a surface fit needs at least 3 points, got %d" % (name, n))
    bad = np.flatnonzero(~np.all(np.isfinite(xyz), axis=1))
    if bad.size:
        raise FitError("%s: point %d is not finite (%s)%s" % (
            name, bad[0], ", ".join("%g" % x for x in xyz[bad[0]]),
            "" if bad.size == 1 else "; %d points in all have NaN or infinite coordinates" % bad.size))
    centred = xyz - xyz.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    size = sv[0] if sv[0] > 0 else 0.0
    if size == 0.0:
        raise FitError("%s: all %d points coincide" % (name, n))
    if sv[1] <= 1e-9 * size:
        raise FitError("%s: all %d points lie on one line; a surface needs points spread in two directions"
                       % (name, n))


def _coordinates(points, name):
    if _is_document_object(points):
        return _document_object_points(points)
    # Kernel objects of FreeCAD's Points, Mesh and Part modules.
    if _is_shape(points):
        return _vector_list([v.Point for v in points.Vertexes], name)
    if hasattr(points, "Points") and not isinstance(points, (list, tuple, np.ndarray)):
        return _vector_list(points.Points, name)
    if isinstance(points, np.ndarray):
        return _array(points, name)
    try:
        seq = list(points)
    except TypeError:
        raise FitError("%s: expected points (an (n, 3) array, a list of Vectors, a Points, Mesh or Shape), "
                       "got %s" % (name, type(points).__name__)) from None
    if seq and all(hasattr(p, "x") and hasattr(p, "y") and hasattr(p, "z") for p in seq):
        return _vector_list(seq, name)
    return _array(seq, name)


def _is_document_object(obj):
    return hasattr(obj, "TypeId") and hasattr(obj, "Document")


def _document_object_points(obj):
    """The point data of a document object (Points, Mesh or Shape, in that order)."""
    label = getattr(obj, "Label", getattr(obj, "Name", "object"))
    for prop in ("Points", "Mesh"):
        kernel = getattr(obj, prop, None)
        if kernel is not None and hasattr(kernel, "Points"):
            return _vector_list(kernel.Points, label)
    shape = getattr(obj, "Shape", None)
    if shape is not None and _is_shape(shape):
        if shape.isNull() or not shape.Vertexes:
            raise FitError("%s: its shape has no vertices to fit" % label)
        return _vector_list([v.Point for v in shape.Vertexes], label)
    raise FitError("%s: it holds no points, mesh or shape to fit" % label)


def _is_shape(x):
    return hasattr(x, "Vertexes") and hasattr(x, "ShapeType")


def _vector_list(vectors, name):
    # Mesh points are MeshPoint objects with x, y, z; Vectors have the same.
    try:
        xyz = np.array([(p.x, p.y, p.z) for p in vectors], dtype=float)
    except (AttributeError, TypeError, ValueError):
        raise FitError("%s: expected points with x, y and z coordinates" % name) from None
    return xyz.reshape(-1, 3)


def _array(value, name):
    try:
        xyz = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise FitError("%s: expected numbers: an (n, 3) array or a list of (x, y, z)" % name) from None
    if xyz.size == 0:
        return xyz.reshape(0, 3)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise FitError("%s: expected shape (n, 3), got %s" % (name, xyz.shape))
    return xyz
