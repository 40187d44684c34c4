# SPDX-License-Identifier: GPL-3.0-or-later
"""Knot vectors: solver convention <-> OpenCASCADE (distinct knots + multiplicities).

Solver convention (docs/architecture.md):

* non-periodic: the full knot vector ``t``, ``n + degree + 1`` non-decreasing
  values, clamped or not; the domain is ``[t[degree], t[n]]``.
* periodic: ``n + 1`` values ``t[0..n]`` of one period, ``t[n] = t[0] + T``;
  knots in ``[t[0], t[0] + T)`` carry their multiplicity, ``t[n]`` is a single
  closing value. The first non-empty span is influenced by poles
  ``0..degree``.

OpenCASCADE stores a periodic curve as distinct knots ``k[0..m]`` with
``k[m] = k[0] + T``, multiplicities with ``mult[0] == mult[m]`` and
``sum(mult[:-1]) == n``; its first span ``[k[0], k[1]]`` is influenced by
poles ``0..degree`` whatever ``mult[0]`` is (measured, see
docs/conversion.md). The two conventions therefore map onto each other
without moving any pole.
"""

import math

import numpy as np

from ._convert_errors import ConversionError
from ._convert_validate import as_float_array


def occt_to_flat(knots, mults, periodic):
    """Flatten OpenCASCADE knots and multiplicities to the solver convention.

    Parameters
    ----------
    knots : sequence of float, shape (m + 1,)
        Distinct knots as returned by ``getKnots()``.
    mults : sequence of int, shape (m + 1,)
        Multiplicities as returned by ``getMultiplicities()``.
    periodic : bool

    Returns
    -------
    numpy.ndarray, float64, shape (n + degree + 1,) or (n + 1,) if periodic
    """
    knots = np.asarray(knots, dtype=np.float64)
    mults = np.asarray(mults, dtype=np.int64)
    if not periodic:
        return np.repeat(knots, mults)
    return np.concatenate([np.repeat(knots[:-1], mults[:-1]), knots[-1:]])


def flat_to_occt(flat, periodic):
    """Group a validated solver knot vector into distinct knots + multiplicities.

    Parameters
    ----------
    flat : numpy.ndarray, shape (n + degree + 1,) or (n + 1,) if periodic
        Output of :func:`check_knots`.
    periodic : bool

    Returns
    -------
    (list of float, list of int)
        Distinct knots and their multiplicities, as ``buildFromPolesMultsKnots``
        wants them. For a periodic vector the closing knot gets the
        multiplicity of the first one, as OpenCASCADE requires.
    """
    body = flat[:-1] if periodic else flat
    knots, mults = _group(body)
    if periodic:
        knots.append(float(flat[-1]))
        mults.append(mults[0])
    return knots, mults


def _group(values):
    """Distinct values (exact equality) and their run lengths."""
    knots, mults = [], []
    for value in values:
        if knots and value == knots[-1]:
            mults[-1] += 1
        else:
            knots.append(float(value))
            mults.append(1)
    return knots, mults


def check_knots(knots, n, degree, periodic, name="knots"):
    """Validate a knot vector in the solver convention.

    Parameters
    ----------
    knots : array_like, shape (n + degree + 1,) or (n + 1,) if periodic
    n : int
        Number of poles in this direction.
    degree : int
        Already validated degree.
    periodic : bool
    name : str
        Argument name used in error messages ("knots", "knots_u", ...).

    Returns
    -------
    numpy.ndarray, float64
    """
    flat = as_float_array(knots, name)
    expected = n + 1 if periodic else n + degree + 1
    kind = "periodic: n + 1" if periodic else "n + degree + 1"
    if flat.ndim != 1 or flat.size != expected:
        raise ConversionError(
            f"{name} must be a flat vector of {expected} values ({kind} with "
            f"n = {n} poles, degree {degree}), got shape {flat.shape}")
    _check_sorted_finite(flat, name)
    if periodic:
        _check_periodic(flat, n, degree, name)
    else:
        _check_open(flat, n, degree, name)
    return flat


def check_pole_count(n, degree, periodic, name="poles"):
    """Raise if ``n`` poles cannot carry a B-spline of this degree."""
    need = 2 if periodic else degree + 1
    if n < need:
        raise ConversionError(
            f"{name}: {n} poles are too few for a {'periodic ' if periodic else ''}"
            f"degree-{degree} B-spline (need at least {need})")


def _check_sorted_finite(flat, name):
    bad = np.flatnonzero(~np.isfinite(flat))
    if bad.size:
        raise ConversionError(f"{name} must be finite; {name}[{bad[0]}] = {flat[bad[0]]!r}")
    drops = np.flatnonzero(np.diff(flat) < 0.0)
    if drops.size:
        i = int(drops[0])
        raise ConversionError(
            f"{name} must be non-decreasing; {name}[{i}] = {flat[i]!r} > "
            f"{name}[{i + 1}] = {flat[i + 1]!r}")


def _check_open(flat, n, degree, name):
    if not flat[degree] < flat[n]:
        raise ConversionError(
            f"{name}: empty parameter domain [{name}[{degree}], {name}[{n}]] = "
            f"[{flat[degree]!r}, {flat[n]!r}]")
    knots, mults = _group(flat)
    for i, (knot, mult) in enumerate(zip(knots, mults)):
        end = i in (0, len(knots) - 1)
        limit = degree + 1 if end else degree
        if mult > limit:
            where = "end" if end else "interior"
            raise ConversionError(
                f"{name}: {where} knot {knot!r} has multiplicity {mult}, above "
                f"{'degree + 1' if end else 'degree'} = {limit}")


def _check_periodic(flat, n, degree, name):
    if not flat[n] > flat[n - 1]:
        raise ConversionError(
            f"{name}: the closing knot {name}[{n}] = {flat[n]!r} must be larger "
            f"than {name}[{n - 1}] = {flat[n - 1]!r} (periodic knots list one "
            f"period, t[n] = t[0] + period, once)")
    knots, mults = _group(flat[:-1])
    for knot, mult in zip(knots, mults):
        if mult > degree:
            raise ConversionError(
                f"{name}: periodic knot {knot!r} has multiplicity {mult}, above "
                f"degree = {degree}")


def relabel_turns(knots, degree, periodic, first, last, period=2.0 * math.pi):
    """Shift knots by the whole periods that OpenCASCADE took off a periodic
    parameter range [first, last].

    ``BRepBuilderAPI_MakeEdge``/``MakeFace`` fold ranges of periodic curves
    and surfaces into their base period; the converted NURBS then starts
    there. Only the labels change: the geometry at t + k * period is the same.

    Parameters
    ----------
    knots : numpy.ndarray
        Solver-convention knots of the converted direction.
    degree : int
    periodic : bool
    first, last : float
        The range that was asked for.
    period : float
        Period of the original geometry in this direction.

    Returns
    -------
    numpy.ndarray
        The knots, shifted so that the domain is exactly [first, last].
    """
    lo = knots[0] if periodic else knots[degree]
    hi = knots[-1] if periodic else knots[len(knots) - degree - 1]
    shift = first - lo
    tol = 1e-12 * max(1.0, abs(first), abs(last))
    turns = round(shift / period)
    if abs(shift - period * turns) > tol or abs((last - hi) - shift) > tol:
        raise RuntimeError(
            f"internal: the conversion moved the range [{first}, {last}] to [{lo}, {hi}]")
    if shift == 0.0:
        return knots
    shifted = knots + shift
    shifted[knots == lo], shifted[knots == hi] = first, last
    return shifted
