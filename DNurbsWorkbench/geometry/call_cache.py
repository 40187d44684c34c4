# SPDX-License-Identifier: GPL-3.0-or-later
"""Descriptions of one face made once per round_edges call.

Within one rounding the same faces are described by several users: the spine's
contacts, the end cuts, the radius checks and the seam check each read a face's
surface (``Face.Surface`` copies the geometry, about 17 microseconds) and check
its C++ evaluator against FreeCAD's (a dozen evaluations).  While a call runs
(``one_call``) each description is kept, keyed by the face (hash code, then
isSame and the same orientation: the same TShape and location carry the same
surface) or, for the analytic evaluators, by the numbers that define them.
Outside a call nothing is kept, and nothing outlives the call that made it: a
face's geometry is read afresh by every rounding.
"""

from contextlib import contextmanager

_active = None          # {table name: {key: value}} of the running call, or None


@contextmanager
def one_call():
    """Keep descriptions until the outermost ``with one_call()`` ends."""
    global _active
    if _active is not None:
        yield
        return
    _active = {}
    try:
        yield
    finally:
        _active = None


def per_face(table, face, make):
    """``make(face)``, made once per face and call (every time outside a call)."""
    return per_shapes(table, (face,), make)


def per_shapes(table, shapes, make):
    """``make(*shapes)``, made once per tuple of shapes and call: the same shapes are
    the isSame ones of the same orientation, found by their hash codes."""
    if _active is None:
        return make(*shapes)
    key = tuple(s.hashCode() for s in shapes)
    bucket = _active.setdefault(table, {}).setdefault(key, [])
    orientations = tuple(s.Orientation for s in shapes)
    for known, known_orientations, value in bucket:
        if known_orientations == orientations and \
                all(a.isSame(b) for a, b in zip(known, shapes)):
            return value
    value = make(*shapes)
    # the shapes are kept with their value: their TShapes stay alive, so no other
    # shape takes their hash codes while the call runs
    bucket.append((shapes, orientations, value))
    return value


def per_key(table, key, make):
    """``make()``, made once per hashable ``key`` and call."""
    if _active is None:
        return make()
    found = _active.setdefault(table, {})
    if key not in found:
        found[key] = make()
    return found[key]


def oriented(face):
    """The face's OrientedSurface, shared within the call: its surface, sign and
    lazily made evaluator, and ``last_foot``, the foot point its last projection
    found, whoever asked.  That one is only a start for Newton's method (taken when
    a caller has no uv of its own, and kept only if it converges within reach to the
    nearest foot), so which user projected last changes no result beyond round-off."""
    from .oriented_surface import OrientedSurface      # it needs analytic_surface, which needs this
    return per_face("oriented", face, OrientedSurface)
