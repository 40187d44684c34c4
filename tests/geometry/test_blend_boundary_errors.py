# SPDX-License-Identifier: GPL-3.0-or-later
"""The compiled sampling checks of the blends (``_dnurbs.blend_boundary_errors``)
against the Python ``boundary_errors`` on real blends of real faces: planes,
cylinders, cones, spheres and tori, convex and concave, G1 and G2, before and after
the D-NURBS relaxation; the closed-form foot points against OpenCASCADE's
projection; the fallback for other faces; bad input."""

import unittest

import numpy as np

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import blend_patch
from DNurbsWorkbench.geometry.blend_patch import (boundary_errors, build_patch, joined_basis,
                                                  midpoint_checks, spline_of_basis,
                                                  spline_of_net, spline_of_surface,
                                                  surface_from_net)
from DNurbsWorkbench.geometry.chain import ChainSource, build_chain
from DNurbsWorkbench.geometry.dnurbs_blend import V_DEGREE, relax_blend, section_basis
from DNurbsWorkbench.geometry.oriented_surface import OrientedSurface
from tests.geometry import corpus
from tests.geometry.test_analytic_surface import _faces

ORDERS = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
# name: the faces the blend meets
CASES = {"box_edge": "plane/plane convex", "notch_60": "plane/plane concave",
         "cylinder_rim": "cylinder/plane convex, periodic", "boss_on_plate": "cylinder concave",
         "pocket_floor": "cylinder/plane concave", "cone_base": "cone/plane",
         "sphere_on_plate": "sphere/plane", "torus_on_plate": "torus/plane",
         "slot_rim": "closed chain of lines and arcs"}
# |compiled - Python|: gap in mm, angle in rad, r_dk (radius times a curvature);
# r_dk takes the blend's second derivatives, whose round-off carries 1 / |S_v|^2
TOL = (1e-12, 1e-12, 1e-10)


def _source(case, continuity):
    name = case.edges[0]
    chain = build_chain(case.shape, name, case.shape.getElement(name), {})
    return chain, ChainSource(chain, case.radius, 0.9, continuity)


def _patches(chain, source, continuity):
    periodic = chain.closed and len(chain.links) == 1
    return [build_patch(source, i, link.s0, link.s1, periodic, continuity)
            for i, link in enumerate(chain.links)]


def _mids(patch):
    params = list(patch.params) + ([patch.range[1]] if patch.closed else [])
    return [0.5 * (a + b) for a, b in zip(params[:-1], params[1:])]


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestAgainstPython(unittest.TestCase):

    def setUp(self):
        self.cases = {c.name: c for c in corpus.cases()}

    def assert_agree(self, surface, spline, patch, source, continuity, label):
        """The compiled errors at the patch's midpoints equal boundary_errors'."""
        mids = _mids(patch)
        sides = source.sides(mids[0], patch.link)
        found = blend_patch._compiled_errors(spline, mids, sides, continuity, source.radius,
                                             source)
        self.assertIsNotNone(found, label)
        errors, ok = found
        self.assertEqual(errors.shape, (len(mids), 3))
        self.assertTrue(ok.all(), label)
        for k, tm in enumerate(mids):
            python = boundary_errors(surface, tm, sides, continuity, source.radius,
                                     source.section(tm, patch.link))
            for i in range(3):
                self.assertLess(abs(errors[k, i] - python[i]), TOL[i],
                                "%s t=%g, error %d" % (label, tm, i))
        return errors

    def test_adaptive_surfaces(self):
        """The closed-form quintic patches that build_patch samples."""
        for continuity in ("G1", "G2"):
            for name in CASES:
                chain, source = _source(self.cases[name], continuity)
                for patch in _patches(chain, source, continuity):
                    spline = spline_of_basis(patch.basis, patch.poles, patch.v_knots,
                                             patch.v_degree)
                    errors = self.assert_agree(patch.surface, spline, patch, source,
                                               continuity, "%s %s" % (name, continuity))
                    # the checks see real errors (not zeros): below the tolerances,
                    # the build's end condition, but not all nil
                    self.assertGreater(errors[:, 1].max(), 0.0, name)
                    if continuity == "G1":
                        self.assertEqual(errors[:, 2].max(), 0.0)

    def test_relaxed_surfaces(self):
        """The relaxed net on the joined basis, given as arrays and read off the
        Part surface (what midpoint_errors does)."""
        for continuity in ("G1", "G2"):
            for name in ("box_edge", "cylinder_rim", "cone_base", "slot_rim", "torus_on_plate"):
                chain, source = _source(self.cases[name], continuity)
                patches = _patches(chain, source, continuity)
                closed = chain.closed and len(patches) > 1
                joined = joined_basis(patches, closed)
                vb = section_basis(8)
                net, _ = relax_blend(patches, joined, continuity, vb=vb, closed=chain.closed)
                v_occ, v_degree = vb.occ, V_DEGREE
                surface = surface_from_net(net, joined, v_occ, v_degree)
                read = spline_of_surface(surface)
                given = spline_of_net(net, joined, v_occ, v_degree)
                self.assertEqual(read.u_periodic, given.u_periodic)
                np.testing.assert_array_equal(read.poles, given.poles)
                np.testing.assert_allclose(read.u_knots, given.u_knots, rtol=0, atol=1e-12)
                for patch in patches:
                    self.assert_agree(surface, read, patch, source, continuity,
                                      "%s relaxed %s" % (name, continuity))

    def test_curvature_offset(self):
        """G2 rows to the faces' curvature plus the ball's (an apex's G1 blends):
        the offset is the source's ball_offset."""
        chain, source = _source(self.cases["cylinder_rim"], "G1")
        source.hold_g2_rows(-source.side / source.radius)
        self.assertNotEqual(source.ball_offset, 0.0)
        for patch in _patches(chain, source, "G2"):
            spline = spline_of_basis(patch.basis, patch.poles, patch.v_knots, patch.v_degree)
            self.assert_agree(patch.surface, spline, patch, source, "G2", "offset")

    def test_spline_derivatives(self):
        """S and its derivatives on the blend net against Part's getDN, open and
        periodic (the closed rim), inside spans and at sample parameters."""
        core = solver._core()
        for name in ("box_edge", "cylinder_rim"):
            chain, source = _source(self.cases[name], "G2")
            for patch in _patches(chain, source, "G2"):
                s = spline_of_basis(patch.basis, patch.poles, patch.v_knots, patch.v_degree)
                for t in list(patch.params[:4]) + _mids(patch)[:4]:
                    for v in (0.0, 0.37, 1.0):
                        ours = core.spline_surface_derivatives(
                            s.poles, s.u_knots, s.u_degree, s.u_periodic, s.v_knots,
                            s.v_degree, t, v)
                        surface = patch.surface
                        theirs = [surface.value(t, v)] + [surface.getDN(t, v, i, j)
                                                         for i, j in ORDERS]
                        for k in range(6):
                            scale = max(1.0, float(np.abs(ours[k]).max()))
                            self.assertLess(np.abs(ours[k] - np.array(tuple(theirs[k]))).max(),
                                            1e-11 * scale, "%s row %d" % (name, k))

    def test_same_checks_in_build(self):
        """midpoint_checks with and without the compiled path give the same list."""
        chain, source = _source(self.cases["cone_base"], "G2")
        patch = _patches(chain, source, "G2")[0]
        mids = _mids(patch)
        spline = spline_of_basis(patch.basis, patch.poles, patch.v_knots, patch.v_degree)
        compiled = midpoint_checks(patch.surface, spline, mids, source, patch.link, "G2")
        python = midpoint_checks(patch.surface, None, mids, source, patch.link, "G2")
        self.assertEqual(len(compiled), len(python))
        for a, b in zip(compiled, python):
            self.assertTrue(all(isinstance(x, float) for x in a))
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-10)


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestFootPoints(unittest.TestCase):

    def test_against_projection(self):
        """Points off placed, mirrored, Reversed faces of every kind (a spindle torus
        and a cone from its apex too) project to OpenCASCADE's foot point."""
        core = solver._core()
        rng = np.random.default_rng(11)
        for label, face in _faces():
            oriented = OrientedSurface(face)
            native = oriented.analytic
            for _ in range(20):
                u, v = rng.uniform(0.1, 6.2), rng.uniform(-1.3, 1.3)
                frame = native.frame(u, v)
                if frame is None:
                    continue
                point = frame[0] + rng.uniform(-0.3, 0.3) * frame[1]
                uv = core.foot_parameters(native, point)
                ours = native.derivatives(uv[0], uv[1])[0]
                theirs = oriented.value(*oriented.parameter(point))
                self.assertLess(np.abs(ours - theirs).max(), 1e-12 * max(1.0, np.abs(point).max()),
                                label)


class TestFallback(unittest.TestCase):

    def test_other_faces_stay_in_python(self):
        """A blend on a B-spline face: no compiled check, midpoint_checks is
        boundary_errors."""
        case = {c.name: c for c in corpus.cases()}["bspline_face"]
        chain, source = _source(case, "G2")
        patch = _patches(chain, source, "G2")[0]
        mids = _mids(patch)
        sides = source.sides(mids[0], patch.link)
        spline = spline_of_basis(patch.basis, patch.poles, patch.v_knots, patch.v_degree)
        self.assertIsNone(blend_patch._compiled_errors(spline, mids, sides, "G2",
                                                       source.radius, source))
        checks = midpoint_checks(patch.surface, spline, mids, source, patch.link, "G2")
        for tm, errs in zip(mids, checks):
            self.assertEqual(errs, boundary_errors(patch.surface, tm, sides, "G2",
                                                   source.radius,
                                                   source.section(tm, patch.link)))


@unittest.skipUnless(solver.available(), "compiled solver not built")
class TestBadInput(unittest.TestCase):

    def setUp(self):
        case = {c.name: c for c in corpus.cases()}["box_edge"]
        chain, source = _source(case, "G2")
        self.patch = _patches(chain, source, "G2")[0]
        self.faces = [s.analytic for s in source.sides(0.0, 0)[:2]]
        self.spline = spline_of_basis(self.patch.basis, self.patch.poles, self.patch.v_knots,
                                      self.patch.v_degree)

    def call(self, **change):
        s = self.spline
        args = dict(poles=s.poles, u_knots=s.u_knots, u_degree=s.u_degree,
                    u_periodic=s.u_periodic, v_knots=s.v_knots, v_degree=s.v_degree,
                    t=[float(self.patch.params[1])], face1=self.faces[0], face2=self.faces[1],
                    offset=0.0, radius=2.0, g2=True)
        args.update(change)
        return solver._core().blend_boundary_errors(**args)

    def test_rejected_with_value_error(self):
        poles = self.spline.poles
        nan_poles = poles.copy()
        nan_poles[1, 2, 0] = np.nan
        bad = [(dict(poles=poles[:, :, :2]), "(nu, nv, 3)"),
               (dict(poles=poles[:-1]), "knots"),
               (dict(poles=nan_poles), "NaN"),
               (dict(v_knots=self.spline.v_knots[1:]), "direction v"),
               (dict(u_knots=self.spline.u_knots[::-1]), "decreasing"),
               (dict(u_degree=7), "degree"),
               (dict(t=[float("nan")]), "t contains"),
               (dict(radius=-1.0), "radius"),
               (dict(offset=float("inf")), "offset")]
        for change, word in bad:
            with self.assertRaises(ValueError, msg=word) as ctx:
                self.call(**change)
            self.assertIn(word, str(ctx.exception))

    def test_degenerate_sample_flagged(self):
        """A net without a normal along its boundary: the sample is left to Python
        (ok False), not answered with a made-up number."""
        flat = self.spline.poles.copy()
        flat[:] = flat[:1]           # every u row alike: S_u = 0
        errors, ok = self.call(poles=flat)
        self.assertFalse(ok[0])
        self.assertTrue(np.isnan(errors[0]).all())

    def test_empty(self):
        errors, ok = self.call(t=[])
        self.assertEqual(errors.shape, (0, 3))
        self.assertEqual(ok.shape, (0,))


if __name__ == "__main__":
    unittest.main()
