# SPDX-License-Identifier: GPL-3.0-or-later
"""Coupling a D-NURBS surface to data (§7.4) and relaxing it.

Approximation: a Hookean spring of constant c from each data point to a
material point (eq. 19), all in one spring set; static equilibrium with
frozen weights is a direct sparse solve. The material points are then moved
to the nearest points of the new surface and the surface relaxed again. Each
half-step lowers E = U(p) + ½ c Σ |d_i - s(u_i, v_i)|² (U of eq. 15), so the
alternation converges, to a surface whose springs pull along its normals.

Interpolation: linear point constraints s(u_i, v_i) = d_i with frozen
weights (§5.2); the equilibrium is the surface of least energy through the
data.
"""

import numpy as np

from .. import solver
from ._fit_input import FitError
from ._fit_gauss_newton import gauss_newton, shape_settled
from ._fit_smoother import LinearSmoother, choose_c
from ._fit_spatial import closest_points, collocation, collocation_matrix


def scalar_stiffness(model, material):
    """K (eq. 16) of one coordinate at frozen weights, scipy.sparse (ncp, ncp)."""
    _, _, K = solver.matrices(model, material, weights="frozen")
    return K[0::4, 0::4]  # the x block; y and z have the same (K = I₃ ⊗ K_s)


class SpringFit:
    """The D-NURBS surface, its spring set and the correspondences."""

    def __init__(self, model, material, points, params, c, K, threads=1, distances=None):
        self.points = points
        self.params = np.array(params, float)
        self.c = float(c)
        self.K = K
        self.threads = threads
        self.sim = solver.Simulation(model, material, weights="frozen", threads=threads)
        self.handle = self.sim.add_springs(self.params, points, self.c)
        self.relaxations = 0
        self.history = []  # total energy after each relaxation + projection
        self.distances = distances
        self.projection = None  # closest points of the current model, once computed

    @property
    def model(self):
        return self.sim.model

    def relax(self):
        rep = self.sim.relax(tol=1e-12, max_steps=20)
        if not rep["converged"]:
            raise FitError("the fit did not reach equilibrium (residual %g)" % rep["residual"])
        self.relaxations += 1
        self.projection = None  # the surface moved

    def run(self, max_rounds, tolerance, size, follow=True):
        """Relax, re-project (update_springs), repeat until the data's
        distances settle (`shape_settled`) or E falls by less than
        tolerance x E; follow=False keeps the correspondences."""
        for _ in range(max_rounds):
            self.relax()
            if not follow:
                return True
            proj = closest_points(self.model, self.points, previous=self.params, threads=self.threads)
            self.params, self.projection = proj["params"], proj
            self.sim.update_springs(self.handle, params=self.params)
            energy = self.energy_at(proj["distance"])
            settled = self.distances is not None and shape_settled(self.distances, proj["distance"], tolerance, size)
            stalled = bool(self.history) and self.history[-1] - energy <= tolerance * max(energy, 1e-300)
            self.history.append(energy)
            self.distances = proj["distance"]
            if settled or stalled:
                return True
        return False

    def energy_at(self, distances):
        return self.deformation_energy() + 0.5 * self.c * float(np.sum(distances ** 2))

    def deformation_energy(self):
        """U of eq. (15) at the current poles: ½ Σ_x P_xᵀ K P_x at frozen weights
        (equal to the Simulation's potential energy, without its spring sums)."""
        P = self.sim.p.reshape(-1, 4)[:, :3]
        return 0.5 * float(np.sum(P * (self.K @ P)))


def approximate(sheet, points, material, c, max_iterations, tolerance, follow, threads, gcv_options):
    """Spring fit; c a number or "gcv". Returns (SpringFit, info dict).

    With follow=True, Gauss-Newton steps find the nearest-point equilibrium
    (`_fit_gauss_newton`), alternating with GCV when asked; the Simulation
    then relaxes the surface with springs at the nearest points and
    re-projects until nothing moves: the result is its equilibrium.
    """
    params = sheet.params if sheet.params is not None else \
        closest_points(sheet.model, points, threads=threads)["params"]
    nearest = sheet.nearest or sheet.params is None
    K = scalar_stiffness(sheet.model, material)
    model, gcv, steps, converged = sheet.model, None, 0, True
    start_distances = None
    if c == "gcv":
        gcv = _gcv(K, model, params, points, gcv_options)
        c = gcv["c"]
    if follow:
        size = max(sheet.lengths)
        rounds, settled = 1, False
        while True:
            # While c may still change, a loose fit is enough to choose the next one.
            loose = gcv is not None and not settled and rounds < gcv_options.get("rounds", 6)
            model, proj, its, converged, _ = gauss_newton(model, params, points, K, c, max_iterations,
                                                          max(tolerance, 1e-4) if loose else tolerance,
                                                          size, threads, nearest)
            # Later rounds search the whole surface again from these params, as the first would
            # without nearest points.
            params, steps, start_distances, nearest = proj["params"], steps + its, proj["distance"], False
            if gcv is None or settled or rounds >= gcv_options.get("rounds", 6):
                break
            # The correspondences depend on c and the best c on them: alternate until c settles.
            new = _gcv(K, model, params, points, gcv_options, rows=(proj["cp"], proj["R"]))
            rounds += 1
            settled = abs(np.log10(new["c"] / c)) < 0.02
            gcv, c = new, new["c"]
        if gcv is not None:
            gcv["rounds"] = rounds
    fit = SpringFit(model, material, points, params, c, K, threads, distances=start_distances)
    polished = fit.run(max_iterations, tolerance, max(sheet.lengths), follow)
    shift = float(np.max(np.abs(fit.distances - start_distances))) if follow else 0.0
    return fit, {"c": c, "gcv": gcv, "iterations": steps, "relaxations": fit.relaxations,
                 "converged": bool(converged and polished), "equilibrium_shift": shift}


def _gcv(K, model, params, points, options, rows=None):
    """GCV at fixed correspondences; rows: (cp, R) collocation rows if known."""
    if rows is None:
        _, B = collocation(model, params)
    else:
        B = collocation_matrix(rows[0], rows[1], model.ncp)
    smoother = LinearSmoother(K, B, points, trace=options.get("trace", "auto"),
                              probes=options.get("probes", 32), seed=options.get("seed", 0))
    info = choose_c(smoother)
    info["trace"] = smoother.describe()
    return info


def interpolate(sheet, points, material, threads):
    """Least-energy surface through the data. Returns the relaxed Simulation."""
    params = sheet.params if sheet.params is not None else \
        closest_points(sheet.model, points, threads=threads)["params"]
    cons = solver.Constraints(sheet.model)
    cons.fix_weights()
    for (u, v), d in zip(params, points):
        cons.point(float(u), float(v), d)
    try:
        sim = solver.Simulation(sheet.model, material, cons, weights="frozen", threads=threads)
        rep = sim.relax(tol=1e-12, max_steps=20)
    except ValueError as exc:
        counts = sheet.model.counts
        raise FitError("interpolate: a %dx%d net of degrees (%d, %d) cannot pass through all %d points (%s); "
                       "use mode='approximate' or more poles"
                       % (counts[0], counts[1], sheet.model.degree_u, sheet.model.degree_v, len(points),
                          exc)) from None
    if not rep["converged"]:
        raise FitError("interpolate: no equilibrium reached (residual %g)" % rep["residual"])
    return sim, params
