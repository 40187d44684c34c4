# SPDX-License-Identifier: GPL-3.0-or-later
"""Rolling-ball contact points against closed forms, OCCT's fillets and OCCT's
offset-surface intersections (independent references)."""

import math
import unittest

import numpy as np
import FreeCAD
import Part

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import bspline_native, contact
from DNurbsWorkbench.geometry.contact import ContactFailure
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from DNurbsWorkbench.geometry.spine import Spine
from DNurbsWorkbench.geometry.topology import edge_faces
from tests.geometry import corpus

V = FreeCAD.Vector


def _spine(case, radius=None):
    name = case.edges[0]
    edge = case.shape.getElement(name)
    faces = edge_faces(case.shape, name, edge)
    return Spine(edge, faces[0], faces[1], radius or case.radius), edge


def _cases():
    return {c.name: c for c in corpus.cases()}


class TestPlanarWedges(unittest.TestCase):
    """Two planes at interior angle theta: the contact lines lie r cot(theta/2) from the edge."""

    def test_distance_from_edge(self):
        for convex in (True, False):
            for angle in (30, 45, 60, 90, 120, 150):
                shape, edges = corpus.wedge(angle, convex=convex)
                case = corpus.Case("w", shape, edges, 1.7, "")
                spine, edge = _spine(case)
                self.assertEqual(spine.shape.convex, convex)
                self.assertAlmostEqual(math.degrees(spine.shape.angle), angle, places=9)
                expected = 1.7 / math.tan(math.radians(angle) / 2)
                for t in np.linspace(2.0, 18.0, 5):
                    ball = spine.contact(t)
                    axis = np.array([0.0, 0.0, 1.0])
                    for p in (ball.p1, ball.p2):
                        radial = p - axis * p.dot(axis)          # the edge is the z axis
                        self.assertAlmostEqual(np.linalg.norm(radial), expected, places=9)
                        self.assertAlmostEqual(p[2], t, places=9)
                    # the centre is r from both contact points, along the normals
                    for p, n in ((ball.p1, ball.n1), (ball.p2, ball.n2)):
                        side = 1.0 if convex else -1.0
                        self.assertLess(np.linalg.norm(ball.center - (p - side * 1.7 * n)), 1e-9)


# On free-form faces OCCT's fillet walks its contact curves approximately: on the
# loft's BSpline face they are up to 1e-3 mm off the exact rolling-ball locus
# (our points meet the ball conditions to 1e-13 mm, TestBallConditions).  The
# offset-intersection test below is the tight independent check there.
FREE_FORM = ("extrusion_top", "bspline_face")
FREE_FORM_TOL = 2e-3


class TestBallConditions(unittest.TestCase):
    """Each contact point lies on its face, r from the centre, along the face normal
    (checked with OCCT's projection and normals)."""

    def test_all_cases(self):
        for case in corpus.cases():
            spine, edge = _spine(case)
            first, last = edge.ParameterRange
            for s in (0.1, 0.5, 0.9):
                ball = spine.contact(first + s * (last - first))
                for p, face in ((ball.p1, spine.face1), (ball.p2, spine.face2)):
                    u, v = face.Surface.parameter(V(*p))
                    foot = np.array(tuple(face.Surface.value(u, v)))
                    n = np.array(tuple(face.normalAt(u, v)))
                    arm = ball.center - p
                    self.assertLess(np.linalg.norm(foot - p), 1e-10, case.name)
                    self.assertAlmostEqual(np.linalg.norm(arm), case.radius, delta=1e-10)
                    self.assertLess(np.linalg.norm(np.cross(arm, n)) / case.radius, 1e-9,
                                    case.name)


class TestAgainstOpenCascadeFillet(unittest.TestCase):
    """makeFillet's blend is bounded by the same rolling-ball contact curves."""

    def test_contact_points_on_fillet_boundaries(self):
        cases = _cases()
        for name in ("box_edge", "l_inner", "wedge_60", "notch_120", "cylinder_rim",
                     "boss_on_plate", "cone_base", "sphere_on_plate", "extrusion_top",
                     "bspline_face"):
            case = cases[name]
            spine, edge = _spine(case)
            fillet = case.shape.makeFillet(case.radius, [edge])
            boundary = Part.Compound([e for f in fillet.Faces for e in f.Edges])
            first, last = edge.ParameterRange
            for s in (0.2, 0.5, 0.8):
                ball = spine.contact(first + s * (last - first))
                for p in (ball.p1, ball.p2):
                    d = boundary.distToShape(Part.Vertex(V(*p)))[0]
                    self.assertLess(d, FREE_FORM_TOL if name in FREE_FORM else 2e-6,
                                    "%s: contact point %.2e mm off OCCT's" % (name, d))


class TestAgainstOffsetIntersection(unittest.TestCase):
    """The ball centres lie on the intersection of the two offset surfaces (OCCT)."""

    def test_free_form_faces(self):
        cases = _cases()
        for name in ("bspline_face", "extrusion_top", "revolution_rim", "cone_base"):
            case = cases[name]
            spine, edge = _spine(case)
            offsets = []
            for face, surf in ((spine.face1, spine.s1), (spine.face2, spine.s2)):
                # OffsetSurface offsets along the surface's own normal
                offsets.append(Part.OffsetSurface(face.Surface, -spine.side * surf.sign *
                                                  spine.radius))
            curves = offsets[0].intersectSS(offsets[1])
            spine_curves = Part.Compound([c.toShape() for c in curves])
            first, last = edge.ParameterRange
            for s in (0.25, 0.5, 0.75):
                ball = spine.contact(first + s * (last - first))
                d = spine_curves.distToShape(Part.Vertex(V(*ball.center)))[0]
                self.assertLess(d, 1e-6, "%s: centre %.2e mm off the offsets' intersection"
                                % (name, d))


def _named(shape, predicate):
    """Name of the one edge of ``shape`` for which ``predicate`` holds."""
    names = corpus.edges_where(shape, predicate, "asked for")
    assert len(names) == 1, names
    return names[0]


def _analytic_pairs():
    """(label, spine) for edges between two elementary surfaces of every kind,
    convex and concave, a hole's rim and floor, and a mirrored (left-handed) solid."""
    cases = _cases()
    out = []
    for name in ("box_edge", "l_inner", "wedge_60", "notch_30", "cylinder_rim", "boss_on_plate",
                 "pocket_rim", "pocket_floor", "cone_base", "sphere_on_plate", "torus_on_plate"):
        out.append((name, _spine(cases[name])[0]))
    at_z = lambda z: lambda e: (e.isClosed() and not e.Degenerated and  # noqa: E731
                                abs(e.BoundBox.ZMin - z) < 1e-9 and abs(e.BoundBox.ZMax - z) < 1e-9)
    cap = Part.makeSphere(8).cut(Part.makeBox(20, 20, 20, V(-10, -10, 3)))
    out.append(("sphere/plane convex", _spine(corpus.Case("", cap, [_named(cap, at_z(3))], 1.5, ""))[0]))
    ring = Part.makeTorus(10, 3).cut(Part.makeBox(40, 40, 10, V(-20, -20, 1)))
    for name in corpus.edges_where(ring, at_z(1), "on the cut"):
        out.append(("torus/plane convex " + name, _spine(corpus.Case("", ring, [name], 0.5, ""))[0]))
    peak = Part.makeBox(30, 30, 4, V(-15, -15, -4)).fuse(Part.makeCone(6, 2, 8)).removeSplitter()
    name = _named(peak, at_z(0))
    out.append(("cone/plane concave", _spine(corpus.Case("", peak, [name], 1.0, ""))[0]))
    rim = cases["cylinder_rim"].shape.mirror(V(0, 0, 0), V(1, 0.2, 0.1))
    name = _named(rim, lambda e: e.isClosed() and e.BoundBox.ZMin > 15)
    out.append(("mirrored rim", _spine(corpus.Case("", rim, [name], 2.0, ""))[0]))
    return out


def _both(spine, t, **options):
    """(C++ result or exception, Python result or exception) in section t."""
    origin, axis = spine.plane(t)
    guess = options.pop("guess", None)
    guess = spine._first_guess(t) if guess is None else guess
    out = []
    for solve in (contact.solve_ball, contact.solve_ball_python):
        try:
            out.append(solve(spine.s1, spine.s2, spine.radius, spine.side, origin, axis, guess,
                             **options))
        except ArithmeticError as exc:
            out.append(exc)
    return out


FIELDS = ("center", "p1", "uv1", "n1", "p2", "uv2", "n2")


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestCompiledAgainstPython(unittest.TestCase):
    """Two elementary surfaces go to the C++ solver: it takes the Python path's
    damped Newton steps on its own closed forms and so ends where FreeCAD's
    evaluation does, to round-off.  (The tests above check the same contacts
    against closed forms and OCCT's fillets.)"""

    def test_same_contacts(self):
        pairs = _analytic_pairs()
        self.assertEqual(len(pairs), 16)
        for label, spine in pairs:
            self.assertIsNotNone(spine.s1.analytic, label)
            self.assertIsNotNone(spine.s2.analytic, label)
            span = spine.last - spine.first
            for t in np.linspace(spine.first - 0.1 * span, spine.last + 0.1 * span, 7):
                (ball, x), (ref, x_ref) = _both(spine, t)
                self.assertLess(np.abs(x - x_ref).max(), 1e-12, label)
                for field in FIELDS:
                    ours, theirs = getattr(ball, field), getattr(ref, field)
                    self.assertEqual(ours.shape, theirs.shape)
                    self.assertLess(np.abs(ours - theirs).max(), 1e-12, "%s %s" % (label, field))

    def test_ball_as_big_as_the_hole(self):
        """A ball of the hole's radius on the pocket floor: the wall's offset is the
        axis (c_u = 0), the system singular from some guesses; both paths fail there
        alike and agree elsewhere."""
        case = _cases()["pocket_floor"]
        spine = _spine(case, radius=8.0)[0]
        failures = 0
        for t in np.linspace(spine.first - 1, spine.last + 1, 9):
            ours, theirs = _both(spine, t)
            if isinstance(theirs, Exception):
                failures += 1
                self.assertIsInstance(ours, ContactFailure)
                self.assertEqual(str(ours), str(theirs))
            else:
                self.assertLess(np.abs(ours[1] - theirs[1]).max(), 1e-12)
        self.assertGreater(failures, 0)

    def test_stalled(self):
        """Out of iterations: the same ContactFailure (and residual) from both."""
        spine = _spine(_cases()["cone_base"])[0]
        ours, theirs = _both(spine, 1.0, guess=spine._first_guess(1.0) + 0.3, max_iter=2)
        self.assertIsInstance(theirs, ContactFailure)
        self.assertIsInstance(ours, ContactFailure)
        self.assertIn("did not converge", str(ours))
        self.assertEqual(str(ours), str(theirs))

    def test_degenerate_start(self):
        """Starting at a cone's apex (no normal) raises the Python path's
        ArithmeticError, not a ContactFailure, on both paths."""
        cone = Part.makeCone(0, 3, 4)
        faces = sorted(cone.Faces, key=lambda f: type(f.Surface).__name__)   # Cone, Plane
        s1, s2 = OrientedSurface(faces[0]), OrientedSurface(faces[1])
        origin, axis = np.array([0.0, 0.0, 3.0]), np.array([1.0, 0.0, 0.0])
        messages = []
        for solve in (contact.solve_ball, contact.solve_ball_python):
            with self.assertRaises(ArithmeticError) as ctx:
                solve(s1, s2, 0.5, 1.0, origin, axis, np.array([1.0, 0.0, 0.5, 0.5]))
            self.assertNotIsInstance(ctx.exception, ContactFailure)
            messages.append(str(ctx.exception))
        self.assertEqual(messages, ["degenerate surface point"] * 2)

    def test_not_a_number(self):
        """NaN input is a ValueError naming it, from either path."""
        spine = _spine(_cases()["cylinder_rim"])[0]
        origin, axis = spine.plane(1.0)
        guess = spine._first_guess(1.0)
        for solve in (contact.solve_ball, contact.solve_ball_python):
            bad_guess = guess.copy()
            bad_guess[2] = float("nan")
            for args, word in (((spine.radius, origin, axis, bad_guess), "guess"),
                               ((float("nan"), origin, axis, guess), "radius"),
                               ((spine.radius, origin * np.inf, axis, guess), "origin")):
                radius, o, a, g = args
                with self.assertRaises(ValueError) as ctx:
                    solve(spine.s1, spine.s2, radius, spine.side, o, a, g)
                self.assertIn(word, str(ctx.exception))


# Edges of the analytic corpus whose shape, converted to B-spline faces
# (BRepBuilderAPI_NurbsConvert keeps the topology's numbering), gives rational
# (cylinder, sphere, torus) and polynomial (plane) B-spline pairs, convex and concave.
_CONVERTED = ("box_edge", "l_inner", "cylinder_rim", "boss_on_plate", "pocket_floor",
              "sphere_on_plate", "torus_on_plate")
# the corpus cases with B-spline faces of their own (a loft, a converted box, a
# B-spline-topped prism; extrusion_top's face is a SurfaceOfExtrusion, Python path)
_FREE_FORM = ("bspline_face", "nurbs_box", "bspline_prism")


def _bspline_pairs():
    """(label, spine, analytic case or None) for edges with a B-spline face on at
    least one side."""
    cases = _cases()
    out = [(name, _spine(cases[name])[0], None) for name in _FREE_FORM]
    for name in _CONVERTED:
        case = cases[name]
        nurbs = case.shape.toNurbs()
        out.append(("nurbs " + name, _spine(corpus.Case("", nurbs, case.edges, case.radius, ""))[0],
                    case))
    return out


def _agree(test, ours, theirs, label, tol=1e-12):
    (ball, x), (ref, x_ref) = ours, theirs
    test.assertLess(np.abs(x - x_ref).max(), tol, label)
    for field in FIELDS:
        test.assertLess(np.abs(getattr(ball, field) - getattr(ref, field)).max(), tol,
                        "%s %s" % (label, field))


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestCompiledBSplineAgainstPython(unittest.TestCase):
    """A B-spline face has a C++ evaluator too (OrientedSurface.native): any pair of
    elementary and B-spline faces goes to the C++ solver, which ends where FreeCAD's
    getDN evaluation does, also past the face's parameter box (both continue the end
    spans), for the same reasons when it fails."""

    @classmethod
    def setUpClass(cls):
        cls.pairs = _bspline_pairs()

    def test_native_evaluators(self):
        core = solver._core()
        for label, spine, _ in self.pairs:
            kinds = {type(s.native) for s in (spine.s1, spine.s2)}
            self.assertIn(core.OrientedBSplineSurface, kinds, label)
            self.assertNotIn(type(None), kinds, label)
            for s in (spine.s1, spine.s2):
                if isinstance(s.native, core.OrientedBSplineSurface):
                    self.assertIsNone(s.analytic, label)     # blend_patch's elementary-only key
                    self.assertEqual(s.native.sign, s.sign)
        rational = [label for label, spine, _ in self.pairs
                    if any(isinstance(s.surface, Part.BSplineSurface) and s.surface.isURational()
                           or isinstance(s.surface, Part.BSplineSurface) and s.surface.isVRational()
                           for s in (spine.s1, spine.s2))]
        self.assertGreaterEqual(len(rational), 4, rational)
        # a surface of extrusion has no C++ evaluator: that face stays with Python
        spine = _spine(_cases()["extrusion_top"])[0]
        self.assertEqual({s.native is None for s in (spine.s1, spine.s2)}, {True, False})

    def test_frames_match_freecad(self):
        """The C++ frame (S, n, S_u, S_v, n_u, n_v) is OrientedSurface.frame_vectors'
        to round-off, inside the knot range and past it."""
        for label, spine, _ in self.pairs:
            for s in (spine.s1, spine.s2):
                if not isinstance(s.surface, Part.BSplineSurface):
                    continue
                u0, u1, v0, v1 = s.surface.bounds()
                for fu, fv in ((0.3, 0.6), (-0.05, 0.5), (0.5, 1.05), (1.1, -0.1)):
                    u, v = u0 + fu * (u1 - u0), v0 + fv * (v1 - v0)
                    ours = s.native.frame(u, v)
                    if ours is None:
                        continue
                    theirs = np.array([tuple(w) for w in s.frame_vectors(u, v)])
                    scale = max(1.0, np.abs(theirs).max())
                    self.assertLess(np.abs(ours - theirs).max(), 1e-12 * scale, label)

    def test_same_contacts(self):
        for label, spine, _ in self.pairs:
            span = spine.last - spine.first
            for t in np.linspace(spine.first - 0.1 * span, spine.last + 0.1 * span, 7):
                ours, theirs = _both(spine, t)
                if isinstance(theirs, Exception):
                    self.assertEqual(type(ours), type(theirs), label)
                    self.assertEqual(str(ours), str(theirs), label)
                    continue
                _agree(self, ours, theirs, "%s t=%g" % (label, t))

    def test_converted_faces_touch_the_analytic_ones(self):
        """The ball on the converted (B-spline) faces touches the original elementary
        faces: its centre is r from each along the face normal (OCCT's projection)."""
        for label, spine, case in self.pairs:
            if case is None:
                continue
            original = _spine(case)[0]
            for t in np.linspace(spine.first, spine.last, 4):
                ball, _ = _both(spine, t)[0]
                for face in (original.face1, original.face2):
                    u, v = face.Surface.parameter(V(*ball.center))
                    foot = np.array(tuple(face.Surface.value(u, v)))
                    self.assertAlmostEqual(np.linalg.norm(ball.center - foot), spine.radius,
                                           places=9, msg=label)

    def test_past_the_parameter_box(self):
        """Guesses outside a B-spline face's knot range: both paths evaluate the
        continued end spans and agree (converged or not)."""
        spine = _spine(_cases()["nurbs_box"])[0]
        t = spine.first
        guess = spine._first_guess(t)
        u0, u1, v0, v1 = spine.s1.surface.bounds()
        guess[:2] += (-0.2 * (u1 - u0), -0.2 * (v1 - v0))
        ours, theirs = _both(spine, t, guess=guess)
        if isinstance(theirs, Exception):
            self.assertEqual(str(ours), str(theirs))
        else:
            _agree(self, ours, theirs, "past the box")

    def test_stalled(self):
        spine = _spine(_cases()["bspline_face"])[0]
        t = 0.5 * (spine.first + spine.last)
        ours, theirs = _both(spine, t, guess=spine._first_guess(t) + 0.3, max_iter=2)
        self.assertIsInstance(theirs, ContactFailure)
        self.assertIsInstance(ours, ContactFailure)
        self.assertIn("did not converge", str(ours))
        self.assertEqual(str(ours), str(theirs))

    def test_degenerate_start(self):
        """At a converted sphere's pole (a collapsed row of poles: S_u = 0) both paths
        raise the frame's ArithmeticError."""
        sphere = Part.makeSphere(3).toNurbs()
        cap = sphere.Faces[0]
        s1 = OrientedSurface(cap)
        self.assertIsInstance(s1.native, solver._core().OrientedBSplineSurface)
        u0, u1, v0, v1 = cap.Surface.bounds()
        pole = cap.Surface.value(u0, v1)
        origin, axis = np.array(tuple(pole)), np.array([1.0, 0.0, 0.0])
        messages = []
        for solve in (contact.solve_ball, contact.solve_ball_python):
            with self.assertRaises(ArithmeticError) as ctx:
                solve(s1, s1, 0.5, 1.0, origin, axis, np.array([u0, v1, 0.5 * (u0 + u1), v0]))
            self.assertNotIsInstance(ctx.exception, ContactFailure)
            messages.append(str(ctx.exception))
        self.assertEqual(messages, ["degenerate surface point"] * 2)

    def test_bad_surface_argument(self):
        with self.assertRaises(ValueError) as ctx:
            solver._core().solve_ball("plane", "plane", 1.0, 1.0, np.zeros(3), np.array([0, 0, 1.0]),
                                      np.zeros(4), 1e-12, 40)
        self.assertIn("AnalyticSurface or an OrientedBSplineSurface", str(ctx.exception))
        spline = bspline_native.describe(Part.makeSphere(3).toNurbs().Faces[0].Surface)
        with self.assertRaises(ValueError) as ctx:
            solver._core().OrientedBSplineSurface(spline, 0.5)
        self.assertIn("sign", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
