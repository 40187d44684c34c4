# SPDX-License-Identifier: GPL-3.0-or-later
"""Validation of NURBS arrays (poles, weights, degree, periodic flag).

Two degree limits exist: OpenCASCADE geometry allows 1..25 (``MAX_DEGREE``),
which is what conversion accepts by default; the D-NURBS solver supports
1..5 (``SOLVER_MAX_DEGREE``), which callers feeding the solver pass as
``max_degree``.
"""

import numbers

import numpy as np

from ._convert_errors import ConversionError

MAX_DEGREE = 25        # BSplCLib::MaxDegree() in OpenCASCADE 7.6
SOLVER_MAX_DEGREE = 5  # limit of the compiled D-NURBS core


def as_degree(degree, name="degree", max_degree=MAX_DEGREE):
    """Return ``degree`` as an int in 1..max_degree or raise ConversionError."""
    integral = isinstance(degree, numbers.Integral) or (
        isinstance(degree, numbers.Real) and float(degree).is_integer())
    if isinstance(degree, (bool, np.bool_)) or not integral:
        raise ConversionError(f"{name} must be an integer, got {degree!r}")
    degree = int(degree)
    if not 1 <= degree <= max_degree:
        limit = {MAX_DEGREE: "OpenCASCADE", SOLVER_MAX_DEGREE: "the solver"}.get(
            max_degree, "the caller")
        raise ConversionError(
            f"{name} {degree} is outside 1..{max_degree} (the limit of {limit})")
    return degree


def as_flag(value, name):
    """Return a periodicity flag as bool; only bools and 0/1 are accepted."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, numbers.Integral) and value in (0, 1):
        return bool(value)
    raise ConversionError(f"{name} must be True or False, got {value!r}")


def as_float_array(values, name):
    """Convert to a float64 array, naming ``name`` if that is impossible."""
    try:
        array = np.array(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ConversionError(f"{name} is not a numeric array: {exc}") from None
    return array


def as_poles(poles, axes, dim, name="poles"):
    """Validate control points.

    Parameters
    ----------
    poles : array_like, shape (n, dim) for ``axes == ("n",)`` or
        (nu, nv, dim) for ``axes == ("nu", "nv")``
    axes : tuple of str
        Names of the leading axes, used in the error message.
    dim : int
        2 or 3 coordinates per pole.

    Returns
    -------
    numpy.ndarray, float64, shape (*leading, dim)
    """
    array = as_float_array(poles, name)
    if array.ndim != len(axes) + 1 or array.shape[-1] != dim:
        want = "(" + ", ".join(axes + (str(dim),)) + ")"
        raise ConversionError(f"{name} must have shape {want}, got {array.shape}")
    _check_finite(array, name)
    return array


def as_weights(weights, shape, name="weights"):
    """Validate weights: finite, strictly positive, of the given shape.

    Returns
    -------
    numpy.ndarray, float64, shape ``shape``
    """
    array = as_float_array(weights, name)
    if array.shape != tuple(shape):
        raise ConversionError(
            f"{name} must have shape {tuple(shape)} (one per pole), got {array.shape}")
    _check_finite(array, name)
    bad = np.argwhere(array <= 0.0)
    if bad.size:
        index = tuple(int(i) for i in bad[0])
        raise ConversionError(
            f"{name} must be > 0; {name}{list(index)} = {array[index]!r}")
    return array


def _check_finite(array, name):
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        index = tuple(int(i) for i in bad[0])
        raise ConversionError(
            f"{name} must be finite; {name}{list(index)} = {array[index]!r}")


def model_size(poles):
    """Size of a pole net used to scale tolerances (at least 1).

    Parameters
    ----------
    poles : numpy.ndarray, shape (..., dim)
    """
    flat = poles.reshape(-1, poles.shape[-1])
    extent = float(np.max(np.abs(flat))) if flat.size else 0.0
    return max(1.0, extent)
