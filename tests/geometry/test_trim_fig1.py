# SPDX-License-Identifier: GPL-3.0-or-later
"""geometry/trim_fig1.py: the paper's Fig. 1 examples run, stay valid while they move,
and settle where their spring pulls them."""
import math
import unittest

import numpy as np

import DNurbsWorkbench.solver as S
from DNurbsWorkbench.geometry import trim_fig1


@unittest.skipUnless(S.available(), "solver not built")
class Fig1Test(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.results = {"triangle": trim_fig1.triangle(), "annulus": trim_fig1.annulus()}

    def test_trimming_curves_are_the_papers(self):
        _, loops, _, _ = trim_fig1.triangle_setup()
        self.assertEqual([[c.ncp for c in loop] for loop in loops], [[4, 4, 4]])
        _, loops, _, _ = trim_fig1.annulus_setup()
        self.assertEqual([c.ncp for c in loops], [25, 25])
        for curve in loops:  # exact circles: every sampled point at the radius
            (cx, cy), r = (2.5, 2.5), (2.2 if curve is loops[0] else 1.0)
            for t in np.linspace(0, 12, 97):
                x, y, z = curve.evaluate(t)
                self.assertAlmostEqual(math.hypot(x - cx, y - cy), r, places=12)

    def test_every_snapshot_is_a_valid_trimmed_face(self):
        for name, result in self.results.items():
            for step, face in zip(result["steps"], result["faces"]):
                with self.subTest(name=name, step=step):
                    self.assertTrue(face.isValid())
                    self.assertEqual(len(face.Wires), 1 if name == "triangle" else 2)

    def test_rest_shapes_have_the_analytic_areas(self):
        scale = {"triangle": 25.0, "annulus": 20.0}  # mm per parameter unit
        area = {"triangle": 0.5 * 3.2 * 3.2, "annulus": math.pi * (2.2 ** 2 - 1.0 ** 2)}
        for name, result in self.results.items():
            expected = area[name] * scale[name] ** 2
            self.assertLess(abs(result["faces"][0].Area - expected) / expected, 1e-6, name)

    def test_the_spring_lifts_the_patch_and_the_motion_settles(self):
        for name, result in self.results.items():
            with self.subTest(name):
                u, v = result["spring_point"]
                target = np.array(result["spring_target"])
                start = np.array(tuple(result["faces"][0].Surface.value(u, v)))
                gap0 = np.linalg.norm(start - target)
                self.assertLess(result["spring_gap"], 0.05 * gap0)
                kinetic = [e["kinetic"] for e in result["energy"]]
                self.assertEqual(kinetic[0], 0.0)
                self.assertLess(kinetic[-1], 1e-3 * max(kinetic))


if __name__ == "__main__":
    unittest.main()
