# SPDX-License-Identifier: GPL-3.0-or-later
"""Building a cross-section surface in a frame of its own (a FreeCAD.Placement).

The generators and spring targets are moved rigidly into the frame's local
coordinates, the surface is built there, and the results (surface net,
generators, shape) are moved back. Rigid motions of a NURBS act on its
control points only, so this is exact.
"""

import numpy as np

import FreeCAD

from .generators import moved


def _rigid(placement):
    """(R (3, 3), t (3,)) of a FreeCAD.Placement."""
    m = placement.toMatrix()
    R = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
    return R, np.array([m.A14, m.A24, m.A34])


def to_local(frame, profile, trajectory, springs):
    """((profile, trajectory) in local coordinates, springs there, frame or None)."""
    if frame is None:
        return (profile, trajectory), list(springs), None
    if not isinstance(frame, FreeCAD.Placement):
        raise ValueError("frame: expected a FreeCAD.Placement, got %s" % type(frame).__name__)
    R, t = _rigid(frame)
    Ri, ti = R.T, -R.T @ t  # the inverse motion
    local_springs = []
    for spring in springs:
        try:
            u, v, target, k = spring
            target = Ri @ np.array([float(target[0]), float(target[1]), float(target[2])]) + ti
        except (TypeError, ValueError, IndexError):
            local_springs.append(spring)  # let the builder's check name the bad spring
            continue
        local_springs.append((u, v, target, k))
    return (moved(profile, Ri, ti), moved(trajectory, Ri, ti)), local_springs, frame


def placed_result(result, frame):
    """``result`` (a CrossSectionResult in local coordinates) moved back by ``frame``."""
    if frame is None:
        return result
    R, t = _rigid(frame)
    for model in (result.surface, result.profile, result.trajectory):
        p = model.p.reshape(-1, 4)
        p[:, :3] = p[:, :3] @ R.T + t
        model.p = p.ravel()
    shape = result.shape.copy()
    shape.transformShape(frame.toMatrix(), True)  # copy=True: the geometry itself is moved
    result.shape = shape
    return result
