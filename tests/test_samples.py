# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbsWorkbench/samples.py: the shipped sample parts are what their builders make."""

import os
import unittest

from DNurbsWorkbench import paths, samples


def bspline_data(shape):
    """Poles, weights, knots, multiplicities and degrees of a sample's one B-spline."""
    if shape.Faces:
        s = shape.Faces[0].Surface
        return (s.getPoles(), s.getWeights(), s.getUKnots(), s.getVKnots(), s.getUMultiplicities(),
                s.getVMultiplicities(), s.UDegree, s.VDegree)
    c = shape.Edges[0].Curve
    return (c.getPoles(), c.getWeights(), c.getKnots(), c.getMultiplicities(), c.Degree)


def as_tuples(data):
    """Vectors compare with a tolerance; tuples of floats compare exactly."""
    if hasattr(data, "x"):
        return (data.x, data.y, data.z)
    if isinstance(data, (list, tuple)):
        return tuple(as_tuples(d) for d in data)
    return data


class TestSamples(unittest.TestCase):

    def test_every_sample_file_matches_its_builder_exactly(self):
        for file_name, builder in samples.SAMPLES.items():
            with self.subTest(sample=file_name):
                self.assertTrue(os.path.isfile(paths.sample_path(file_name)))
                loaded = as_tuples(bspline_data(samples.sample_shape(file_name)))
                built = as_tuples(bspline_data(getattr(samples, builder)()))
                self.assertEqual(loaded, built)

    def test_kinds(self):
        patch = samples.sample_shape("wavy_patch.brep")
        self.assertEqual(type(patch.Faces[0].Surface).__name__, "BSplineSurface")
        arc = samples.sample_shape("arc_curve.brep")
        self.assertEqual(type(arc.Edges[0].Curve).__name__, "BSplineCurve")

    def test_unknown_sample(self):
        with self.assertRaises(ValueError) as caught:
            samples.sample_shape("nothing.brep")
        self.assertIn("wavy_patch.brep", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
