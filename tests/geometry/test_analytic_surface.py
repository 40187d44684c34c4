# SPDX-License-Identifier: GPL-3.0-or-later
"""The C++ evaluator of elementary surfaces against FreeCAD's own evaluation
(Surface.value / getDN, OpenCASCADE's parametrizations), placed, mirrored (a
left-handed frame) and on Reversed faces."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import analytic_surface
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from tests.geometry import corpus

V = FreeCAD.Vector
ORDERS = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))


def _solids():
    """One solid per kind (the cone twice: a frustum, R > 0 with a negative
    semi-angle, and one from its apex, R = 0; the torus twice: ring and spindle)."""
    return {"box": Part.makeBox(2, 3, 4), "cylinder": Part.makeCylinder(3, 5),
            "frustum": Part.makeCone(4, 1, 5), "apex_cone": Part.makeCone(0, 3, 4),
            "sphere": Part.makeSphere(2.5), "ring_torus": Part.makeTorus(5, 1.5),
            "spindle_torus": Part.makeTorus(2, 3)}


def _placed(shape, mirrored):
    out = shape.copy()
    out.Placement = FreeCAD.Placement(V(3, -2, 5), FreeCAD.Rotation(V(1, 2, 3), 37))
    return out.mirror(V(1, 0, 0), V(1, 0.3, 0.2)) if mirrored else out


def _faces():
    """(label, face) of every placed and mirrored solid."""
    for name, shape in _solids().items():
        for mirrored in (False, True):
            for i, face in enumerate(_placed(shape, mirrored).Faces):
                yield "%s%s face %d" % (name, " mirrored" if mirrored else "", i + 1), face


def _xyz(v):
    return np.array((v.x, v.y, v.z))


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestAgainstFreeCAD(unittest.TestCase):

    def test_value_and_derivatives(self):
        rng = np.random.default_rng(5)
        kinds, handed = set(), set()
        for label, face in _faces():
            surface = face.Surface
            native = OrientedSurface(face).analytic
            self.assertIsNotNone(native, label)
            kinds.add(type(surface).__name__)
            for _ in range(25):
                # past the faces' ranges too: the rolling ball may touch there
                u, v = rng.uniform(-7, 7), rng.uniform(-1.5, 1.5)
                ours = native.derivatives(u, v)
                self.assertEqual(ours.shape, (6, 3))
                theirs = [surface.value(u, v)] + [surface.getDN(u, v, i, j) for i, j in ORDERS]
                for k in range(6):
                    err = np.abs(ours[k] - _xyz(theirs[k])).max()
                    self.assertLess(err, 1e-12, "%s, row %d at (%g, %g)" % (label, k, u, v))
            if not isinstance(surface, Part.Plane):
                d = native.derivatives(0.3, 0.2)
                handed.add(bool(np.dot(np.cross(d[1], d[2]), _xyz(surface.Axis)) > 0))
        self.assertEqual(kinds, set(analytic_surface.KINDS))
        # the mirrored solids' frames are left-handed: both kinds were met
        self.assertEqual(handed, {True, False})

    def test_oriented_frame(self):
        """n, n_u, n_v as OrientedSurface.frame_vectors makes them from FreeCAD's
        derivatives, Forward and Reversed faces alike."""
        rng = np.random.default_rng(6)
        orientations = set()
        for label, face in _faces():
            oriented = OrientedSurface(face)
            orientations.add(face.Orientation)
            for _ in range(10):
                u, v = rng.uniform(-7, 7), rng.uniform(-1.4, 1.4)
                ours = oriented.analytic.frame(u, v)
                theirs = oriented.frame_vectors(u, v)
                for k in range(6):
                    # n_u, n_v carry 1/|S_u x S_v|: near a pole they are large
                    scale = max(1.0, float(np.abs(_xyz(theirs[k])).max()))
                    err = np.abs(ours[k] - _xyz(theirs[k])).max()
                    self.assertLess(err, 1e-12 * scale, "%s, row %d" % (label, k))
        self.assertEqual(orientations, {"Forward", "Reversed"})

    def test_degenerate_points(self):
        """Where S_u x S_v vanishes there is no frame (None), as the Python frame
        raises there."""
        sphere = OrientedSurface(Part.makeSphere(2).Faces[0])
        self.assertIsNone(sphere.analytic.frame(0.4, math.pi / 2))
        with self.assertRaises(ArithmeticError):
            sphere.frame_vectors(0.4, math.pi / 2)
        apex = OrientedSurface(Part.makeCone(0, 3, 4).Faces[0])
        self.assertIsNone(apex.analytic.frame(1.0, 0.0))


class TestOtherSurfaces(unittest.TestCase):

    def test_no_description(self):
        """Free-form, revolved and extruded surfaces stay with the Python path."""
        cases = {c.name: c for c in corpus.cases()}
        kinds = set()
        for name in ("bspline_face", "extrusion_top", "revolution_rim"):
            case = cases[name]
            for face in case.shape.Faces:
                kind = type(face.Surface).__name__
                if kind not in analytic_surface.KINDS:
                    kinds.add(kind)
                    self.assertIsNone(OrientedSurface(face).analytic, name)
        self.assertTrue({"BSplineSurface", "SurfaceOfRevolution",
                         "SurfaceOfExtrusion"} <= kinds, kinds)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestBadInput(unittest.TestCase):

    def test_rejected_with_value_error(self):
        core = solver._core()
        x, y, z = (1, 0, 0), (0, 1, 0), (0, 0, 1)
        bad = [("Ellipsoid", x, y, z, 1.0, 0.0, 1.0, "kind"),
               ("Cylinder", x, (0, 2, 0), z, 1.0, 0.0, 1.0, "orthonormal"),
               ("Cylinder", x, y, z, float("nan"), 0.0, 1.0, "finite"),
               ("Cylinder", x, y, z, -1.0, 0.0, 1.0, "radius"),
               ("Cone", x, y, z, 1.0, 2.0, 1.0, "semi-angle"),
               ("Toroid", x, y, z, 3.0, 0.0, 1.0, "minor"),
               ("Plane", x, y, z, 0.0, 0.0, 0.5, "sign")]
        for kind, a, b, c, radius, second, sign, word in bad:
            with self.assertRaises(ValueError) as ctx:
                core.AnalyticSurface(kind, (0, 0, 0), a, b, c, radius, second, sign)
            self.assertIn(word, str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
