# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/fit.py: dn.fit_surface on real data, measured independently.

Distances are measured with OpenCASCADE (distToShape on the returned
Part.Face), known surfaces are evaluated analytically or by Part, and the
spring equilibrium is checked against a dense numpy solve built here from
the solver's K and the collocation rows at the reported correspondences.
"""

import unittest

import FreeCAD
import numpy as np
import Part

import DNurbsWorkbench as dn
from DNurbsWorkbench.geometry import _fit_samples as samples
from DNurbsWorkbench.geometry._fit_frame import thin_plate_material
from DNurbsWorkbench.geometry.fit import FitError, fit_surface


def occt_distances(face, points):
    return np.array([Part.Vertex(FreeCAD.Vector(*map(float, p))).distToShape(face)[0] for p in points])


def spline_in_space(nu=6, nv=7, degree=(3, 3), size=(40.0, 30.0), seed=4):
    """A non-rational B-spline over [0, 1]² with x = Lx u, y = Ly v exactly
    (poles at the Greville abscissae) and random heights: it lies in the
    space of a (nu, nv) net of that degree on uniform knots."""
    from DNurbsWorkbench.geometry._fit_frame import greville, uniform_knots
    rng = np.random.default_rng(seed)
    ku, kv = uniform_knots(nu, degree[0]), uniform_knots(nv, degree[1])
    gu, gv = greville(ku, degree[0], nu), greville(kv, degree[1], nv)
    P = np.zeros((nu, nv, 3))
    P[..., 0] = size[0] * gu[:, None]
    P[..., 1] = size[1] * gv[None, :]
    P[..., 2] = rng.uniform(-4.0, 4.0, (nu, nv))
    return dn.solver.Surface(P, np.ones((nu, nv)), ku, kv, degree[0], degree[1])


class InterpolateTest(unittest.TestCase):
    def test_exact_data_from_the_space_are_recovered_exactly(self):
        truth = spline_in_space()
        rng = np.random.default_rng(1)
        params = rng.uniform(0.0, 1.0, (120, 2))
        params[:4] = [[0, 0], [1, 0], [0, 1], [1, 1]]
        data = np.array([truth.evaluate(u, v) for u, v in params])
        plane = Part.makePlane(40.0, 30.0)  # parametrized by x and y: u = x / 40, v = y / 30
        face, report = fit_surface(data, poles=(6, 7), degree=(3, 3), mode="interpolate", initial=plane)
        self.assertEqual(report["mode"], "interpolate")
        got = dn.solver.Surface.from_part(face.Surface)
        np.testing.assert_allclose(got.poles, truth.poles, atol=1e-9)
        grid = np.linspace(0, 1, 9)
        for u in grid:
            for v in grid:
                q = face.Surface.value(u, v)
                np.testing.assert_allclose((q.x, q.y, q.z), truth.evaluate(u, v), atol=1e-9)
        self.assertLess(occt_distances(face, data).max(), 1e-9)

    def test_fewer_data_than_unknowns_pass_through_every_point(self):
        data = samples.hemisphere_19()
        face, report = fit_surface(data, poles=(7, 7), degree=(2, 2), mode="interpolate")
        self.assertLess(occt_distances(face, data).max(), 1e-9)
        self.assertLess(report["max"], 1e-9)
        self.assertGreater(report["energy"], 0.0)

    def test_least_energy_among_interpolants(self):
        # Any other surface of the space through the same points at the same
        # parameters has more energy: perturb along the constraints' null space.
        data = samples.convex_concave_19()
        face, report = fit_surface(data, poles=(7, 7), degree=(2, 2), mode="interpolate")
        model = dn.solver.Surface.from_part(face.Surface)
        from DNurbsWorkbench.geometry._fit_spatial import collocation
        _, B = collocation(model, report["params"])
        B = B.toarray()
        null = np.linalg.svd(B)[2][B.shape[0]:]
        material = thin_plate_material(self.lengths(data))
        _, _, K = dn.solver.matrices(model, material, weights="frozen")
        Ks = K[0::4, 0::4].toarray()
        P = model.poles.reshape(-1, 3)
        U = 0.5 * np.sum(P * (Ks @ P))
        self.assertAlmostEqual(U, report["energy"], delta=1e-8 * U)
        rng = np.random.default_rng(0)
        for _ in range(5):
            dP = null.T @ rng.normal(size=(null.shape[0], 3)) * 0.05
            self.assertGreater(0.5 * np.sum((P + dP) * (Ks @ (P + dP))), U)
            np.testing.assert_allclose(B @ (P + dP), B @ P, atol=1e-9)  # still interpolates

    @staticmethod
    def lengths(data):
        from DNurbsWorkbench.geometry._fit_frame import plane_sheet
        return plane_sheet(data, (7, 7), (2, 2)).lengths

    def test_inconsistent_data_are_refused(self):
        data = samples.noisy_scan(200, noise=0.5)
        with self.assertRaisesRegex(ValueError, "interpolate: a 5x5 net"):
            fit_surface(data, poles=(5, 5), degree=(2, 2), mode="interpolate")


class ApproximateTest(unittest.TestCase):
    def test_rms_falls_as_c_rises(self):
        data = samples.noisy_scan(600, noise=0.5, seed=3)
        rms = []
        for c in (1.0, 30.0, 1e3, 3e4, 1e6):
            face, report = fit_surface(data, poles=(8, 8), degree=(3, 3), c=c)
            d = occt_distances(face, data)
            rms.append(np.sqrt(np.mean(d ** 2)))
            self.assertAlmostEqual(report["rms"], rms[-1], delta=1e-6 * max(1.0, rms[-1]))
            self.assertEqual(report["c"], c)
        self.assertTrue(all(a > b for a, b in zip(rms, rms[1:])), rms)

    def test_noisy_samples_of_a_known_surface_lie_within_the_noise(self):
        noise = 0.2
        data = samples.noisy_scan(3000, noise=noise, seed=9)
        face, report = fit_surface(data, poles=(10, 10), degree=(3, 3), c="gcv")
        # Residuals of a good fit are the noise: rms close to its standard deviation.
        self.assertLess(abs(report["rms"] - noise), 0.1 * noise)
        # The fitted surface against the truth where the data are: at the
        # material points of the data (their nearest points).
        model = dn.solver.Surface.from_part(face.Surface)
        feet = np.array([model.evaluate(u, v) for u, v in report["params"][::3]])
        errors = feet[:, 2] - samples.scan_surface(feet[:, 0], feet[:, 1])
        self.assertLess(np.sqrt(np.mean(errors ** 2)), 0.25 * noise)
        # (the worst of a thousand, near an edge where fewer data hold the sheet)
        self.assertLess(np.abs(errors).max(), 1.5 * noise)
        # and over the sheet's inner part, evaluated by Part
        s = face.Surface
        inner = [s.value(u, v) for u in np.linspace(0.1, 0.9, 9) for v in np.linspace(0.1, 0.9, 9)]
        self.assertLess(max(abs(q.z - samples.scan_surface(q.x, q.y)) for q in inner), noise)
        self.assertIn("exact", report["gcv"]["trace"])
        self.assertGreater(report["gcv"]["edf"], 10)
        self.assertLess(report["gcv"]["edf"], 100)

    def test_result_is_the_spring_equilibrium_at_nearest_points(self):
        data = samples.noisy_scan(800, noise=0.3, seed=5)
        c = 2000.0
        # The tolerance bounds the rms of the last round's distance changes (10x that for
        # single points): tight enough that the last projection moves the correspondences
        # of the equilibrium by far less than the bound below.
        face, report = fit_surface(data, poles=(8, 8), degree=(3, 3), c=c, tolerance=1e-9)
        model = dn.solver.Surface.from_part(face.Surface)
        from DNurbsWorkbench.geometry._fit_frame import plane_sheet
        from DNurbsWorkbench.geometry._fit_spatial import collocation
        material = thin_plate_material(plane_sheet(data, (8, 8), (3, 3)).lengths)
        _, _, K = dn.solver.matrices(model, material, weights="frozen")
        Ks = K[0::4, 0::4].toarray()
        feet, B = collocation(model, report["params"])
        B = B.toarray()
        # (K + c BᵀB) P = c Bᵀ D at the reported correspondences (eq. 19 springs)
        P_ref = np.linalg.solve(Ks + c * B.T @ B, c * B.T @ data)
        scale = np.abs(data).max()
        np.testing.assert_allclose(model.poles.reshape(-1, 3), P_ref, atol=1e-6 * scale)
        # ... and the correspondences are the nearest points of that surface
        np.testing.assert_allclose(np.linalg.norm(data - feet, axis=1), occt_distances(face, data), atol=1e-7)

    def test_stopping_early_costs_no_accuracy(self):
        # The creep at the free edges is not run: a few steps, and a fit run far longer
        # (tolerance 100x tighter) lowers the rms by less than the rms's own sampling error
        # (σ / √(2n) for n residuals of deviation σ): the noise decides, not the stopping.
        data = samples.noisy_scan(3000, noise=0.2, seed=2)
        face, report = fit_surface(data, poles=(10, 10), degree=(3, 3))
        self.assertTrue(report["converged"])
        self.assertLessEqual(report["iterations"], 5)
        _, longer = fit_surface(data, poles=(10, 10), degree=(3, 3), tolerance=1e-8, max_iterations=60)
        self.assertGreater(longer["iterations"], 2 * report["iterations"])
        self.assertLess(report["rms"] - longer["rms"], longer["rms"] / np.sqrt(2 * len(data)))
        d = occt_distances(face, data[::30])
        np.testing.assert_allclose(report["distances"][::30], d, atol=1e-6)

    def test_fewer_data_than_unknowns(self):
        data = samples.hemisphere_19()
        face, report = fit_surface(data, poles=(7, 7), degree=(2, 2), c=1e6)
        self.assertTrue(report["converged"])
        self.assertLess(occt_distances(face, data).max(), 1e-3 * 10.0)
        # GCV on exact data asks for (almost) interpolation
        face, report = fit_surface(data, poles=(7, 7), degree=(2, 2), c="gcv")
        self.assertGreater(report["gcv"]["edf"], 18.9)
        self.assertLess(report["rms"], 1e-4)

    def test_a_hundred_thousand_points(self):
        data = samples.noisy_scan(100000, noise=0.2, seed=1)
        face, report = fit_surface(data, poles=(12, 12), degree=(3, 3))
        self.assertTrue(report["converged"])
        self.assertLess(abs(report["rms"] - 0.2), 0.02)
        sub = data[::500]
        np.testing.assert_allclose(report["distances"][::500], occt_distances(face, sub), atol=1e-6)

    def test_fixed_attachments(self):
        grid = samples.wave_25_grid()
        data = grid.reshape(-1, 3)
        params = np.array([(i / 4, j / 4) for i in range(5) for j in range(5)])
        face, report = fit_surface(data, poles=(5, 5), degree=(2, 2), c=1e4, params=params, follow=False)
        np.testing.assert_array_equal(report["params"].shape, (25, 2))
        self.assertLess(report["rms"], 0.05)

    def test_input_kinds_give_the_same_fit(self):
        import Mesh
        import Points
        data = samples.convex_concave_19()
        ref, r0 = fit_surface(data)
        vectors = [FreeCAD.Vector(*map(float, p)) for p in data]
        cloud = Points.Points()
        cloud.addPoints(vectors)
        kinds = [vectors, data.tolist(), cloud, Part.Compound([Part.Vertex(v) for v in vectors])]
        mesh = Mesh.Mesh()
        for i in range(0, 18, 3):
            mesh.addFacet(vectors[i], vectors[i + 1], vectors[i + 2])
        for kind in kinds:
            face, r = fit_surface(kind)
            self.assertEqual(r["points"], 19)
            self.assertAlmostEqual(r["rms"], r0["rms"], delta=1e-9)
        face, r = fit_surface(mesh)
        self.assertEqual(r["points"], mesh.CountPoints)


class BadInputTest(unittest.TestCase):
    def test_fewer_than_three_points(self):
        with self.assertRaisesRegex(ValueError, "at least 3 points"):
            fit_surface([(0, 0, 0), (1, 0, 0)])

    def test_collinear_points(self):
        line = [(t, 2 * t, -t) for t in np.linspace(0, 1, 30)]
        with self.assertRaisesRegex(ValueError, "one line"):
            fit_surface(line)
        with self.assertRaisesRegex(ValueError, "coincide"):
            fit_surface([(1, 2, 3)] * 5)

    def test_nan(self):
        data = samples.hemisphere_19()
        data[7, 1] = np.nan
        with self.assertRaisesRegex(ValueError, "point 7 is not finite"):
            fit_surface(data)

    def test_bad_options(self):
        data = samples.hemisphere_19()
        for kwargs, text in (({"mode": "smooth"}, "mode"), ({"poles": (2, 7)}, "poles"), ({"degree": (6, 2)}, "degree"),
                             ({"c": -1.0}, "c: must be > 0"), ({"c": "auto"}, "gcv"), ({"stiffness": 3}, "unknown"),
                             ({"params": np.zeros((3, 2))}, "params"), ({"initial": 3}, "initial")):
            with self.assertRaisesRegex(ValueError, text):
                fit_surface(data, **kwargs)
        with self.assertRaises(FitError):
            fit_surface("not points")

    def test_public_name(self):
        self.assertIs(dn.fit_surface, fit_surface)


if __name__ == "__main__":
    unittest.main()
