# SPDX-License-Identifier: GPL-3.0-or-later
"""Planes, the common frame of the shapes, areas and the rotation between two shapes.

The morph works in one orthonormal frame (origin o, in-plane axes e1, e2, normal n): the
shapes' coordinates are (x, y) in their plane and z = the height along n, which is the
blend (time) axis of the skinned surface. D-NURBS energies are invariant under rigid
motions, so solving in this frame and mapping back is exact.
"""

from dataclasses import dataclass

import numpy as np

from ._morph_errors import NotPlanarError, PlanesNotParallelError

SAMPLES_PER_SPAN = 32
PLANAR_TOLERANCE = 1e-7     # mm per mm of shape size, and at least this many mm
PARALLEL_TOLERANCE = 1e-7   # sine of the angle between the planes' normals


@dataclass
class Frame:
    origin: np.ndarray  # (3,)
    axes: np.ndarray    # (3, 3): rows e1, e2, n

    def local(self, points):
        """World points (k, 3) -> frame coordinates (k, 3)."""
        return (np.asarray(points, float) - self.origin) @ self.axes.T

    def world(self, points):
        return np.asarray(points, float) @ self.axes + self.origin


def sample_params(loop, per_span=SAMPLES_PER_SPAN):
    """Parameters in [0, 1) spread evenly inside every knot span."""
    k = np.unique(loop.knots)
    return np.concatenate([np.linspace(a, b, per_span, endpoint=False) for a, b in zip(k, k[1:])])


def fitted_plane(loop, name):
    """(centre, unit normal, size) of the best-fit plane of the loop's poles and samples;
    NotPlanarError if the shape leaves it or spans no plane."""
    points = np.vstack([loop.poles, loop.values(sample_params(loop))])
    centre = points.mean(axis=0)
    _, sigma, vt = np.linalg.svd(points - centre, full_matrices=False)
    size = float(np.ptp(points, axis=0).max())
    normal = vt[2]
    if sigma[1] <= 1e-9 * max(sigma[0], 1e-300):
        raise NotPlanarError(f"{name} is degenerate (it spans no plane)")
    deviation = float(np.abs((points - centre) @ normal).max())
    tolerance = PLANAR_TOLERANCE * max(size, 1.0)
    if deviation > tolerance:
        raise NotPlanarError(f"{name} is not planar: it leaves its best-fit plane by "
                             f"{deviation:.4g} mm (tolerance {tolerance:.2g} mm)")
    return centre, normal, size


def check_parallel(normal_a, normal_b, name_a, name_b):
    sine = float(np.linalg.norm(np.cross(normal_a, normal_b)))
    if sine > PARALLEL_TOLERANCE:
        angle = np.degrees(np.arcsin(min(sine, 1.0)))
        raise PlanesNotParallelError(f"the planes of {name_a} and {name_b} are not parallel "
                                     f"(they meet at {angle:.4g} degrees)")


def in_plane_axes(normal):
    """e1, e2 completing ``normal`` to a right-handed orthonormal frame."""
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    e1 = np.cross(helper, normal)
    e1 /= np.linalg.norm(e1)
    return np.array([e1, np.cross(normal, e1), normal])


def polygon_area_centroid(xy):
    """Signed area and centroid of the closed polygon xy (k, 2) (shoelace formula)."""
    x, y = xy[:, 0], xy[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * cross.sum()
    if area == 0.0:
        return 0.0, xy.mean(axis=0)
    cx = ((x + xn) * cross).sum() / (6.0 * area)
    cy = ((y + yn) * cross).sum() / (6.0 * area)
    return float(area), np.array([cx, cy])


def procrustes_angle(xy_a, xy_b):
    """The rotation angle (radians) best mapping the centred points xy_a (k, 2) onto the
    corresponding centred xy_b (k, 2) in the least-squares sense (2D orthogonal Procrustes:
    maximise sum b_k . R a_k, i.e. tan(angle) = sum a x b / sum a . b)."""
    cross = np.sum(xy_a[:, 0] * xy_b[:, 1] - xy_a[:, 1] * xy_b[:, 0])
    dot = np.sum(xy_a * xy_b)
    return float(np.arctan2(cross, dot))


def rotation2(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])
