# SPDX-License-Identifier: GPL-3.0-or-later
"""The D-NURBS volume of a free-form deformation: its lattice, the embedding of
world points in it, and its equilibrium (or motion) under springs and held faces.

The volume is a non-rational trivariate B-spline (paper §7.7, §8) over the
shape's bounding box, slightly padded on every side that is not held. Its
parameters are world coordinates measured from the box corner and divided by
one length (the largest side): the energy of eq. (15) then weighs every
direction alike whatever the box's proportions, and it does not depend on the
shape's size. Poles sit at the Greville abscissae, so the undeformed volume is
the identity map of the box and the lattice coordinates of a point are exactly
``(x - corner) / length``.

The paper's energy is measured from zero (eq. 15): it would shrink the volume
to a point. A deformation is measured from the rest shape p0 instead,
U = ½ (p - p0)ᵀ K (p - p0), i.e. the generalized force K p0 is added to eq. (17):
without springs the volume stays where it is, and p - p0 is the displacement
of the lattice. Weights are frozen at 1 (a polynomial map), so constraints are
linear and equilibrium is one sparse solve (relax).
"""

import numpy as np

from ._ffd_basis import clamped_knots, greville
from ._ffd_errors import FFDError

FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
RELAX_TOLERANCE = 1e-14  # relative residual; iterative refinement of the direct solve gets there in 2-3 steps
PADDING = 0.05  # of the largest side of the bounding box, on every side not held


class Lattice:
    """The undeformed volume: ``corner`` (3,), ``length`` (scalar), per direction
    ``counts`` (control points), ``degrees``, ``knots`` (flat, clamped uniform)
    and the rest poles ``p0`` (nu, nv, nw, 3)."""

    def __init__(self, box_min, box_max, counts, degrees, held=()):
        box_min, box_max = np.asarray(box_min, float), np.asarray(box_max, float)
        size = box_max - box_min
        largest = float(size.max())
        if not largest > 0:
            raise FFDError("the shape has no extent (its bounding box is a point)")
        pad = PADDING * largest
        lo = box_min - np.array([0.0 if FACES[2 * d] in held else pad for d in range(3)])
        hi = box_max + np.array([0.0 if FACES[2 * d + 1] in held else pad for d in range(3)])
        for d in range(3):
            if hi[d] - lo[d] < 1e-9 * largest:
                raise FFDError("the shape is flat along %s: it cannot hold both %s and %s"
                               % ("xyz"[d], FACES[2 * d], FACES[2 * d + 1]))
        self.corner = lo
        self.length = float((hi - lo).max())
        self.extent = (hi - lo) / self.length  # the parameter domain is [0, extent[d]]
        self.counts = tuple(int(n) for n in counts)
        self.degrees = tuple(int(p) for p in degrees)
        self.knots = [clamped_knots(np.linspace(0.0, self.extent[d], self.counts[d] - self.degrees[d] + 1),
                                    self.degrees[d]) for d in range(3)]
        axes = [greville(self.knots[d], self.degrees[d], self.counts[d]) for d in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        self.p0 = self.corner + self.length * grid

    @property
    def box(self):
        """(lower corner, upper corner) of the volume in world coordinates."""
        return self.corner, self.corner + self.length * self.extent

    def params(self, points):
        """Lattice coordinates (k, 3) of world points (k, 3) in the undeformed volume."""
        return (np.asarray(points, float).reshape(-1, 3) - self.corner) / self.length

    def outside(self, points, slack=1e-9):
        """Boolean (k,): which world points lie outside the volume."""
        u = self.params(points)
        return np.any((u < -slack) | (u > self.extent + slack), axis=1)

    def face_indices(self, name):
        """Flat control point indices (row-major, last index fastest) of a lattice face."""
        d, side = divmod(FACES.index(name), 2)
        index = np.arange(np.prod(self.counts)).reshape(self.counts)
        return np.take(index, 0 if side == 0 else self.counts[d] - 1, axis=d).ravel()

    def volume(self, solver):
        """The undeformed volume as a ``solver.Volume``."""
        return solver.Volume(self.p0, np.ones(self.counts), *self.knots, *self.degrees)


def deform(lattice, solver, material, springs=(), held_faces=(), held_points=(), steps=0, dt=0.01):
    """Displacements (nu, nv, nw, 3) of the lattice poles, and a report dict.

    springs: [(point (3,), target (3,), stiffness)] with material points given by
    where they are in the undeformed volume; held_points: [(3,)] material points
    that stay. ``steps`` = 0 relaxes to equilibrium; otherwise the motion from rest
    is integrated for ``steps`` implicit steps of ``dt`` (eq. 29), so mass and
    damping matter.
    """
    volume = lattice.volume(solver)
    _, _, K = solver.matrices(volume, material, weights="frozen")
    p0 = volume.p
    constraints = solver.Constraints(volume).fix_weights()
    faces = [lattice.face_indices(name) for name in held_faces]
    if faces:
        constraints.fix(np.unique(np.concatenate(faces)))
    for point in held_points:
        constraints.point(*lattice.params(point)[0], np.asarray(point, float))
    sim = solver.Simulation(volume, material, constraints, dt=dt, weights="frozen", cg_iterations=200,
                            cg_tolerance=1e-12)
    sim.set_generalized_force(K @ p0)  # rest shape p0: U = ½ (p - p0)ᵀ K (p - p0)
    if springs:
        params = np.array([lattice.params(point)[0] for point, _, _ in springs])
        targets = np.array([target for _, target, _ in springs], float)
        sim.add_springs(params, targets, np.array([k for _, _, k in springs], float))
    if steps:
        sim.step(int(steps))
        report = {"steps": int(steps), "converged": None, "residual": None}  # a motion, not an equilibrium
    else:
        info = sim.relax(tol=RELAX_TOLERANCE, max_steps=50)
        report = {"steps": info["steps"], "converged": bool(info["converged"]), "residual": info["residual"]}
    moved = sim.model
    report["spring_gaps"] = [(float(np.linalg.norm(np.asarray(point) - target)),
                              float(np.linalg.norm(moved.evaluate(*lattice.params(point)[0]) - target)))
                             for point, target, _ in springs]
    d = (sim.p - p0).reshape(-1, 4)[:, :3].reshape(lattice.counts + (3,))
    return d, report
