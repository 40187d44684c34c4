# SPDX-License-Identifier: GPL-3.0-or-later
"""The compiled runtime seam check (seam_check.py, bspline_native.py) against the
independent checker (continuity.py) on real rounded solids and on OpenCASCADE's own
fillets, the B-spline evaluator against FreeCAD and against exact rational
arithmetic, and validate refusing broken solids."""

import random
import sys
import types
import unittest
from fractions import Fraction

import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import bspline_native, continuity, round_edges, seam_check
from DNurbsWorkbench.geometry.errors import RoundError
from DNurbsWorkbench.geometry.validation import validate
from tests.geometry import corpus

V = FreeCAD.Vector
ORDERS = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
CASES = {c.name: c for c in corpus.cases() + corpus.vertex_cases()}


def _round(name, continuity_kind):
    case = CASES[name]
    return case, round_edges(case.shape, case.edges, case.radius, continuity_kind, **case.options)


def _validate_arguments(name, continuity_kind):
    """(solid, blends, corners, radius, continuity, samples) that round_edges hands to
    validate for this case (captured from the real call)."""
    module = sys.modules["DNurbsWorkbench.geometry.round_edges"]
    calls = []
    original = module.validate_result

    def spy(*args):
        calls.append(args)
        return original(*args)

    module.validate_result = spy
    try:
        _round(name, continuity_kind)
    finally:
        module.validate_result = original
    return calls[-1]


def _compare(test, shape, faces, radius, gap_tol=1e-12, angle_tol=1e-10, r_dk_tol=1e-10):
    """Every seam of ``faces`` by both paths: the same seams in the same order (same
    face pairs), the same numbers.  Returns the compiled path's seams."""
    reference = continuity.shape_seams(shape, faces, samples=17, radius=radius)
    index = seam_check.ShapeSeams(shape, 17, radius)
    ours = index.seams(sorted(index.index_of(f) for f in faces))
    test.assertEqual([s["faces"] for s in ours], [s["faces"] for s in reference])
    for mine, ref in zip(ours, reference):
        label = "faces %s" % (mine["faces"],)
        test.assertTrue(mine["edge"].isSame(ref["edge"]), label)
        test.assertLessEqual(abs(mine["gap"] - ref["gap"]), gap_tol, label)
        test.assertLessEqual(abs(mine["angle"] - ref["angle"]), angle_tol, label)
        test.assertEqual(mine["smooth"], ref["smooth"], label)
        if ref["smooth"]:
            scale = max(1.0, abs(ref["r_dk"]))
            test.assertLessEqual(abs(mine["r_dk"] - ref["r_dk"]), r_dk_tol * scale, label)
            test.assertEqual(len(mine["kappa_a"]), len(ref["kappa_a"]))
            for side in ("kappa_a", "kappa_b"):
                for a, b in zip(mine[side], ref[side]):
                    test.assertLessEqual(abs(a - b), r_dk_tol * scale / radius, label)
        else:
            test.assertIsNone(mine["r_dk"])
    return ours


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestOnRoundedSolids(unittest.TestCase):
    """Our own roundings: planes, cylinders, cones, spheres, tori, B-spline faces,
    periodic blends, degree-11 corner patches, G1 and G2."""

    COMPILED = ("box_edge", "cylinder_rim", "cone_base", "sphere_on_plate", "torus_on_plate",
                "bspline_face", "nurbs_box", "wedge_60", "cube_corner", "l_side_corners")

    def test_compiled_numbers_are_the_checkers(self):
        for kind in ("G1", "G2"):
            for name in self.COMPILED:
                with self.subTest(case=name, continuity=kind):
                    case, solid = _round(name, kind)
                    faces = continuity.new_faces(case.shape, solid)
                    # corner patches are of degree 11: OCCT's own evaluation there rounds
                    # off at ~1e-11 of the second derivatives (exactness test below)
                    seams = _compare(self, solid, faces, case.radius, r_dk_tol=1e-8)
                    self.assertTrue(seams)
                    # a seam whose blend lies a few 1e-8 mm off its edge may stall short of
                    # the foot-point acceptance (1e-9 (1 + |x|) mm) in both paths alike and
                    # go to the checker itself, by a round-off coin flip (bspline_face, seam
                    # 4.4e-8 mm off); every other seam must be measured compiled
                    self.assertTrue(all(s["compiled"] or s["gap"] > 1e-8 for s in seams),
                                    [s["faces"] for s in seams if not s["compiled"]])

    def test_placed_and_mirrored_solids(self):
        # faces with a Location, and left-handed frames on a mirrored solid
        for name in ("cylinder_rim", "cube_corner"):
            case = CASES[name]
            for mirrored in (False, True):
                with self.subTest(case=name, mirrored=mirrored):
                    shape = case.shape.copy()
                    shape.Placement = FreeCAD.Placement(V(3, -2, 5), FreeCAD.Rotation(V(1, 2, 3), 37))
                    if mirrored:
                        shape = shape.mirror(V(1, 0, 0), V(1, 0.3, 0.2))
                    solid = round_edges(shape, case.edges, case.radius, "G2", **case.options)
                    faces = continuity.new_faces(shape, solid)
                    seams = _compare(self, solid, faces, case.radius, r_dk_tol=1e-8)
                    self.assertTrue(all(s["compiled"] for s in seams))

    def test_other_surfaces_fall_back_to_the_checker(self):
        # the extruded and revolved faces (SurfaceOfExtrusion / Revolution) have no C++
        # evaluator: their seams are continuity.py's own, the others compiled
        for name in ("extrusion_top", "revolution_rim"):
            case, solid = _round(name, "G2")
            faces = continuity.new_faces(case.shape, solid)
            seams = _compare(self, solid, faces, case.radius)
            kinds = {s["faces"]: {type(solid.Faces[i - 1].Surface).__name__ for i in s["faces"]}
                     for s in seams}
            for s in seams:
                other = kinds[s["faces"]] - {"Plane", "Cylinder", "Cone", "Sphere", "Toroid",
                                             "BSplineSurface"}
                if other:
                    self.assertFalse(s["compiled"], (name, s["faces"], other))
            self.assertTrue(any(s["compiled"] for s in seams), name)
            self.assertTrue(any(not s["compiled"] for s in seams), name)

    def test_line_starts_are_the_curves_own(self):
        # Line2d curves on the faces are evaluated in Python with Geom2d_Line's own
        # arithmetic: the very same numbers as Curve2d.value
        _, solid = _round("cylinder_rim", "G2")
        lines = 0
        for face in solid.Faces:
            for edge in face.Edges:
                found = face.curveOnSurface(edge)
                if found is None or type(found[0]).__name__ != "Line2d":
                    continue
                lines += 1
                first, last = edge.ParameterRange
                ts = [first + (last - first) * (k + 0.5) / 17 for k in range(17)]
                ours = seam_check._starts(found[0], ts)
                for (u, v), t in zip(ours, ts):
                    theirs = found[0].value(t)
                    self.assertEqual((u, v), (theirs.x, theirs.y))
        self.assertGreater(lines, 0)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestOnOpenCascadeFillets(unittest.TestCase):
    """Part Fillet's faces: cylinders, tori, spheres, rational B-splines (degree 2 x
    10-12).  Where OCCT's edges lie off the faces by up to their tolerance (1e-5 mm)
    the projection does not converge from the edge's curve and the seam goes to the
    Python checker; everything else is compiled."""

    def test_makefillet_seams(self):
        compiled = 0
        for name in ("box_edge", "cylinder_rim", "cube_corner", "nurbs_box", "bspline_prism",
                     "torus_on_plate", "l_side_corners"):
            with self.subTest(case=name):
                case = CASES[name]
                filleted = case.shape.makeFillet(case.radius,
                                                 [case.shape.getElement(n) for n in case.edges])
                faces = continuity.new_faces(case.shape, filleted)
                seams = _compare(self, filleted, faces, case.radius)
                compiled += sum(s["compiled"] for s in seams)
        self.assertGreaterEqual(compiled, 50)

    def test_box_fillet_is_g1_with_unit_jump(self):
        box = Part.makeBox(10, 10, 10)
        edge = [e for e in box.Edges if (e.CenterOfMass - V(5, 0, 10)).Length < 1e-9][0]
        filleted = box.makeFillet(2.5, [edge])
        blend = [f for f in filleted.Faces if "Cylinder" in f.Surface.TypeId]
        seams = [s for s in _compare(self, filleted, blend, 2.5) if s["smooth"]]
        self.assertEqual(len(seams), 2)
        for s in seams:
            self.assertTrue(s["compiled"])
            self.assertAlmostEqual(s["r_dk"], 1.0, places=12)


def _exact_basis(knots, degree, i, u, order):
    """d^order N_{i,degree}(u) in exact rational arithmetic (Cox-de Boor and the
    derivative recursion; the last span closed at the end of the domain)."""
    if order == 0:
        if degree == 0:
            inside = knots[i] <= u < knots[i + 1]
            at_end = u == knots[-1] and knots[i] < knots[i + 1] == knots[-1]
            return Fraction(1) if inside or at_end else Fraction(0)
        out = Fraction(0)
        if knots[i + degree] != knots[i]:
            out += (u - knots[i]) / (knots[i + degree] - knots[i]) * _exact_basis(
                knots, degree - 1, i, u, 0)
        if knots[i + degree + 1] != knots[i + 1]:
            out += (knots[i + degree + 1] - u) / (knots[i + degree + 1] - knots[i + 1]) * \
                _exact_basis(knots, degree - 1, i + 1, u, 0)
        return out
    out = Fraction(0)
    if knots[i + degree] != knots[i]:
        out += degree * _exact_basis(knots, degree - 1, i, u, order - 1) / (knots[i + degree] - knots[i])
    if knots[i + degree + 1] != knots[i + 1]:
        out -= degree * _exact_basis(knots, degree - 1, i + 1, u, order - 1) / (
            knots[i + degree + 1] - knots[i + 1])
    return out


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestBSplineEvaluator(unittest.TestCase):
    def _check_against_freecad(self, surface, tol=1e-10, count=25):
        native = bspline_native.describe(surface)
        self.assertIsNotNone(native)
        u0, u1, v0, v1 = surface.bounds()
        rnd = random.Random(5)
        for _ in range(count):
            u, v = rnd.uniform(u0, u1), rnd.uniform(v0, v1)
            ours = native.derivatives(u, v)
            theirs = [surface.value(u, v)] + [surface.getDN(u, v, i, j) for i, j in ORDERS]
            for row, ref in zip(ours, theirs):
                scale = tol * max(1.0, surface.value(u, v).Length) * max(1.0, ref.Length)
                for k in range(3):
                    self.assertLessEqual(abs(row[k] - ref[k]), scale)
        return native

    def test_against_freecad(self):
        # non-rational blends (periodic on the rim), degree-11 corner patches, and
        # OCCT's rational surfaces, placed off the origin
        _, rim = _round("cylinder_rim", "G2")
        _, corner = _round("cube_corner", "G2")
        cylinder = Part.makeCylinder(3, 5, V(1, 2, 3), V(0.3, 0.4, 1)).Faces[0].toNurbs().Faces[0]
        sphere = Part.makeSphere(2.5, V(-1, 0, 2)).Faces[0].toNurbs().Faces[0]
        surfaces = [f.Surface for f in rim.Faces + corner.Faces + [cylinder, sphere]
                    if isinstance(f.Surface, Part.BSplineSurface)]
        kinds = {(s.UDegree, s.VDegree, s.isUPeriodic(), s.isURational() or s.isVRational())
                 for s in surfaces}
        self.assertIn((11, 11, False, False), kinds)
        self.assertTrue(any(k[2] for k in kinds))     # a periodic one
        self.assertTrue(any(k[3] for k in kinds))     # a rational one
        for surface in surfaces:
            self._check_against_freecad(surface)

    def test_degree_eleven_against_exact_arithmetic(self):
        _, solid = _round("cube_corner", "G2")
        patch = [f.Surface for f in solid.Faces if isinstance(f.Surface, Part.BSplineSurface)
                 and f.Surface.UDegree == 11][0]
        native = bspline_native.describe(patch)
        knots_u = [Fraction(k) for k, m in zip(patch.getUKnots(), patch.getUMultiplicities())
                   for _ in range(m)]
        knots_v = [Fraction(k) for k, m in zip(patch.getVKnots(), patch.getVMultiplicities())
                   for _ in range(m)]
        poles = patch.getPoles()
        u0, u1, v0, v1 = patch.bounds()
        for fu, fv in ((0.23, 0.71), (0.58, 0.12), (1.0, 0.4)):
            u, v = u0 + fu * (u1 - u0), v0 + fv * (v1 - v0)
            bu = [[_exact_basis(knots_u, 11, i, Fraction(u), k) for i in range(len(poles))]
                  for k in range(3)]
            bv = [[_exact_basis(knots_v, 11, j, Fraction(v), k) for j in range(len(poles[0]))]
                  for k in range(3)]
            ours = native.derivatives(u, v)
            size = max(1.0, patch.value(u, v).Length)
            for row, (ku, kv) in zip(ours, ((0, 0),) + ORDERS):
                exact = [float(sum(bu[ku][i] * bv[kv][j] * Fraction(poles[i][j][c])
                                   for i in range(len(poles)) for j in range(len(poles[0]))
                                   if bu[ku][i] and bv[kv][j])) for c in range(3)]
                # relative to the point's size (the poles' round-off) and the row's;
                # OCCT's own evaluation is off by as much at the far end (~3e-11)
                scale = size * max(1.0, max(abs(x) for x in exact))
                for c in range(3):
                    self.assertLessEqual(abs(row[c] - exact[c]), 2e-12 * scale, (fu, fv, ku, kv))

    def test_bad_input_raises_value_error(self):
        core = solver._core()
        net = [[(float(i), float(j), 0.0, 1.0) for j in range(4)] for i in range(4)]
        knots, mults = [0.0, 1.0], [4, 4]
        core.BSplineSurface(net, knots, mults, knots, mults, 3, 3)
        bad = [row[:] for row in net]
        bad[1][2] = (1.0, 2.0, 0.0, -1.0)
        for args in ((bad, knots, mults, knots, mults, 3, 3),                  # weight < 0
                     (net[:3], knots, mults, knots, mults, 3, 3),              # 3 rows for 4 poles
                     ([row[:3] + [(0.0, 0.0)] for row in net], knots, mults, knots, mults, 3, 3),
                     (net, knots, [4, 3], knots, mults, 3, 3),                 # mults off
                     (net, knots, mults, knots, mults, 3, 26),                 # degree 26
                     ([[("a", 0.0, 0.0, 1.0)] * 4] * 4, knots, mults, knots, mults, 3, 3),
                     (5.0, knots, mults, knots, mults, 3, 3)):
            with self.assertRaises(ValueError):
                core.BSplineSurface(*args)
        surface = core.BSplineSurface(net, knots, mults, knots, mults, 3, 3)
        with self.assertRaises(ValueError):
            surface.derivatives(float("nan"), 0.5)

    def test_other_surfaces_are_not_described(self):
        self.assertIsNone(bspline_native.describe(Part.Plane()))
        self.assertIsNone(bspline_native.describe(Part.makeSphere(2).Faces[0].Surface))


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestMeasureSeamInput(unittest.TestCase):
    def test_bad_samples_raise_value_error(self):
        core = solver._core()
        plane = core.AnalyticSurface("Plane", (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1))
        points, tangents, starts = [(0.5, 0.0, 0.0)], [(1.0, 0.0, 0.0)], [(0.5, 0.0)]
        result = core.measure_seam(plane, 1.0, plane, 1.0, points, tangents, starts, starts, 0.9998)
        self.assertEqual(result["status"], "measured")
        self.assertEqual(result["gap"], 0.0)
        for args in ((plane, 1.0, plane, 1.0, points, tangents, starts, [], 0.9998),
                     (plane, 1.0, plane, 1.0, [(float("nan"), 0, 0)], tangents, starts, starts, 0.99),
                     (plane, 1.0, plane, 1.0, [(0.5, 0.0)], tangents, starts, starts, 0.99),
                     (plane, 1.0, plane, 1.0, 7, tangents, starts, starts, 0.99),
                     (plane, 0.0, plane, 1.0, points, tangents, starts, starts, 0.99),
                     ("plane", 1.0, plane, 1.0, points, tangents, starts, starts, 0.99)):
            with self.assertRaises(ValueError):
                core.measure_seam(*args)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestValidateRefuses(unittest.TestCase):
    def test_g1_blend_against_g2_limits(self):
        solid, blends, corners, radius, _, samples = _validate_arguments("box_edge", "G1")
        worst = validate(solid, blends, corners, radius, "G1", samples)
        self.assertGreater(worst["r_dk"], 1e-3)
        with self.assertRaisesRegex(RoundError, r"misses its continuity limits .*r\*dk"):
            validate(solid, blends, corners, radius, "G2", samples)

    def test_same_worst_numbers_as_the_checker(self):
        for name in ("wedge_60", "cube_corner"):
            solid, blends, corners, radius, kind, samples = _validate_arguments(name, "G2")
            worst = validate(solid, blends, corners, radius, kind, samples)
            # the checker's own numbers, grouped as validate groups them
            faces = solid.Faces
            expected = {"gap": 0.0, "angle": 0.0, "r_dk": 0.0, "r_dk_joints": 0.0}
            for group in [b.pieces for b in blends] + [[c.face] for c in corners]:
                pieces = [f for f in faces if any(f.isSame(p) for p in group)]
                for s in continuity.shape_seams(solid, pieces, samples=samples, radius=radius):
                    expected["gap"] = max(expected["gap"], s["gap"])
                    if s["smooth"]:
                        expected["angle"] = max(expected["angle"], s["angle"])
                        joint = all(any(faces[i - 1].isSame(p) for p in group) for i in s["faces"])
                        key = "r_dk_joints" if joint else "r_dk"
                        expected[key] = max(expected[key], s["r_dk"])
            for key, value in expected.items():
                self.assertLessEqual(abs(worst[key] - value), 1e-9 * max(1.0, value), (name, key))

    def test_blend_moved_by_a_micron(self):
        # the blend face of a rounded box edge moved 1e-3 mm along its normal, the
        # solid rebuilt on the same edges (valid: the edges' tolerance grows to 1e-3)
        solid, blends, corners, radius, _, samples = _validate_arguments("box_edge", "G2")
        index = [k for k, f in enumerate(solid.Faces) if f.isSame(blends[0].pieces[0])][0]
        blend = solid.Faces[index]
        u0, u1, v0, v1 = blend.ParameterRange
        surface = blend.Surface.copy()
        surface.translate(blend.normalAt((u0 + u1) / 2, (v0 + v1) / 2) * 1e-3)
        moved = Part.Face(surface, blend.OuterWire)
        moved.fix(1e-7, 1e-7, 1e-2)
        shell = Part.Shell([moved if k == index else f for k, f in enumerate(solid.Faces)])
        broken = Part.Solid(shell)
        broken.fix(1e-7, 1e-7, 1e-2)
        self.assertTrue(broken.isValid())
        piece = [f for f in broken.Faces if isinstance(f.Surface, Part.BSplineSurface)]
        self.assertEqual(len(piece), 1)
        with self.assertRaisesRegex(RoundError, r"misses its continuity limits \(gap 0\.001 mm"):
            validate(broken, [types.SimpleNamespace(pieces=piece)], [], radius, "G1", samples)
        with self.assertRaisesRegex(RoundError, "a new face was lost"):
            validate(broken, blends, corners, radius, "G1", samples)


if __name__ == "__main__":
    unittest.main()
