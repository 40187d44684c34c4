# SPDX-License-Identifier: GPL-3.0-or-later
"""Solver models built from converted arrays evaluate like FreeCAD.

This is the end-to-end check of the knot convention: arrays from
``curve_arrays``/``surface_arrays`` handed to ``dn.solver.Curve``/``Surface``
must give FreeCAD's points to 1e-12 (relative), periodic cases included.
Skipped only when this checkout has no solver facade or its compiled core is
not built (``make`` builds it before the tests run).
"""

import importlib
import math
import os
import unittest

import numpy as np

import Part

from .checks import TOL, V, size_of, xyz
from .support import ROOT, convert
from . import reference_nurbs as ref
from . import test_curve_bspline, test_surface_bspline


def _load_solver():
    """The solver facade of this checkout, or a reason why there is none."""
    if not os.path.exists(os.path.join(ROOT, "DNurbsWorkbench", "solver.py")):
        return None, "DNurbsWorkbench/solver.py is not in this checkout"
    package = convert.__name__.rsplit(".", 1)[0]
    try:
        return importlib.import_module(package + ".solver"), None
    except ImportError as exc:  # SolverNotBuilt is an ImportError
        return None, f"solver not importable: {exc}"


solver, WHY_NOT = _load_solver()


@unittest.skipIf(solver is None, WHY_NOT or "")
class TestSolverModelsFromArrays(unittest.TestCase):

    def test_curves(self):
        cases = [(c.name, c.curve) for c in test_curve_bspline.built_cases()]
        cases.append(("circle edge", Part.makeCircle(2.0, V(1, 2, 3), V(0, 1, 1))))
        cases.append(("ellipse arc", Part.Edge(Part.Ellipse(V(0, 0, 0), 3, 1), 0.4, 4.0)))
        for name, geom in cases:
            with self.subTest(name):
                arrays = convert.curve_arrays(geom, max_degree=convert.SOLVER_MAX_DEGREE)
                model = solver.Curve(arrays["poles"], arrays["weights"], arrays["knots"],
                                     arrays["degree"], arrays["periodic"])
                nurbs = convert.make_bspline_curve(**arrays)
                params = ref.sample_parameters(arrays["knots"], arrays["degree"],
                                               arrays["periodic"], beyond=False)
                worst = max(np.linalg.norm(np.asarray(model.evaluate(u)) - xyz(nurbs.value(u)))
                            for u in params)
                self.assertLess(worst, TOL * size_of(arrays["poles"]))

    def test_surfaces(self):
        cases = [(c[0], test_surface_bspline.occt_surface(c)[0]) for c in test_surface_bspline.CASES]
        cases.append(("torus face", Part.makeTorus(4, 1.2).Faces[0]))
        cases.append(("sphere face", Part.makeSphere(2).Faces[0]))
        for name, geom in cases:
            with self.subTest(name):
                arrays = convert.surface_arrays(geom, loops=False,
                                                max_degree=convert.SOLVER_MAX_DEGREE)
                model = solver.Surface(arrays["poles"], arrays["weights"], arrays["knots_u"],
                                       arrays["knots_v"], arrays["degree_u"], arrays["degree_v"],
                                       arrays["periodic_u"], arrays["periodic_v"])
                nurbs = convert.make_bspline_surface(**arrays)
                params = [ref.sample_parameters(arrays["knots_" + d], arrays["degree_" + d],
                                                arrays["periodic_" + d], count=7, beyond=False)
                          for d in "uv"]
                worst = max(np.linalg.norm(np.asarray(model.evaluate(u, v)) - xyz(nurbs.value(u, v)))
                            for u in params[0] for v in params[1])
                self.assertLess(worst, TOL * size_of(arrays["poles"]))

    def test_from_part_and_to_part(self):
        drilled = Part.makeCylinder(2, 6).cut(Part.makeCylinder(0.5, 6, V(-3, 0, 3), V(1, 0, 0)))
        face = [f for f in drilled.Faces if isinstance(f.Surface, Part.Cylinder)
                and abs(f.Surface.Radius - 2) < 1e-9][0]
        for geom in (Part.makeCircle(2.0, V(1, 2, 3), V(0, 1, 1)), face, Part.makeTorus(4, 1).Faces[0]):
            with self.subTest(type(geom).__name__):
                is_curve = isinstance(geom, Part.Edge)
                model = (solver.Curve if is_curve else solver.Surface).from_part(geom)
                part = model.to_part()
                original = (convert.make_bspline_curve(**convert.curve_arrays(geom)) if is_curve else
                            convert.make_bspline_surface(**convert.surface_arrays(geom, loops=False)))
                getters = (("getKnots", "getMultiplicities", "getWeights", "isPeriodic") if is_curve else
                           ("getUKnots", "getVKnots", "getUMultiplicities", "getVMultiplicities",
                            "getWeights", "isUPeriodic", "isVPeriodic"))
                for getter in getters:
                    self.assertEqual(getattr(part, getter)(), getattr(original, getter)(), getter)
                if is_curve:
                    for u in np.linspace(0, 2 * math.pi, 17):
                        np.testing.assert_allclose(model.evaluate(u), xyz(original.value(u)),
                                                   rtol=0, atol=TOL * 5)
                else:
                    lo_u, hi_u, lo_v, hi_v = original.bounds()
                    for u in np.linspace(lo_u, hi_u, 9):
                        for v in np.linspace(lo_v, hi_v, 5):
                            np.testing.assert_allclose(model.evaluate(u, v), xyz(original.value(u, v)),
                                                       rtol=0, atol=TOL * 6)

    def test_generalized_coordinates_order(self):
        # model.p is [x, y, z, w] per control point, row-major (v fastest).
        surface = test_surface_bspline.occt_surface(test_surface_bspline.CASES[3])[0]
        arrays = convert.surface_arrays(surface)
        model = solver.Surface(arrays["poles"], arrays["weights"], arrays["knots_u"],
                               arrays["knots_v"], arrays["degree_u"], arrays["degree_v"],
                               arrays["periodic_u"], arrays["periodic_v"])
        expected = np.concatenate([arrays["poles"], arrays["weights"][..., None]], axis=-1).ravel()
        np.testing.assert_array_equal(np.asarray(model.p), expected)
        self.assertTrue(math.isfinite(float(np.sum(expected))))


if __name__ == "__main__":
    unittest.main()
