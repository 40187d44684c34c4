# SPDX-License-Identifier: GPL-3.0-or-later
"""Trivariate D-NURBS (solver.Volume): evaluation, parametric derivatives and the
Jacobian J (eqs. 4-9 generalized to three parameters).

References: a slow Cox-de Boor triple sum (tests/solver/models.basis, no code
shared with the C++ core) for the values, and central finite differences of
evaluate() for the derivatives and for every column of J.
"""
import unittest

import numpy as np

import DNurbsWorkbench.solver as S
from tests.solver.models import basis, open_knots
from tests.solver.test_jacobian import fd_jacobian

# Rows of derivatives(): value, u, v, w, uu, uv, uw, vv, vw, ww (as (du, dv, dw)).
DERIVATIVE_ORDERS = ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (1, 1, 0), (1, 0, 1),
                     (0, 2, 0), (0, 1, 1), (0, 0, 2))


def wavy_volume(counts=(4, 3, 5), degrees=(2, 2, 3), rational=True, seed=7):
    """A distorted, optionally rational volume with non-uniform interior knots."""
    rng = np.random.RandomState(seed)
    knots = []
    for n, p in zip(counts, degrees):
        interior = np.sort(rng.uniform(0.2, 0.8, n - p - 1)) if n > p + 1 else []
        knots.append(open_knots(n, p, interior=interior))
    nu, nv, nw = counts
    P = np.zeros(counts + (3,))
    for i in range(nu):
        for j in range(nv):
            for k in range(nw):
                P[i, j, k] = [1.3 * i + 0.2 * np.sin(j + k), 0.9 * j + 0.15 * np.cos(i * k),
                              0.7 * k + 0.1 * i * j]
    P += 0.05 * rng.randn(*P.shape)
    W = 0.6 + rng.rand(*counts) if rational else np.ones(counts)
    return S.Volume(P, W, knots[0], knots[1], knots[2], *degrees)


def reference_point(volume, u, v, w):
    """The rational triple sum of basis products (eq. 7 with a third parameter)."""
    knots = volume.knots
    degrees = volume.degrees
    P, W = volume.poles, volume.weights
    bases = [np.array([basis(i, degrees[d], list(knots[d]), x) for i in range(volume.counts[d])])
             for d, x in enumerate((u, v, w))]
    B = np.einsum("i,j,k->ijk", *bases) * W
    return np.einsum("ijk,ijkx->x", B, P) / B.sum()


def fd_derivative(model, params, order, h=1e-4):
    """A parametric derivative of s by nested central differences of evaluate()."""
    def diff(f, d):
        def g(x):
            e = np.zeros(3)
            e[d] = h
            return (f(x + e) - f(x - e)) / (2 * h)
        return g

    f = lambda x: model.evaluate(*x)  # noqa: E731
    for d, n in enumerate(order):
        for _ in range(n):
            f = diff(f, d)
    return f(np.asarray(params, float))


PARAMS = ((0.0, 0.0, 0.0), (0.31, 0.77, 0.52), (0.9, 0.13, 0.66), (1.0, 1.0, 1.0), (0.55, 0.42, 0.08))
INTERIOR = PARAMS[1:3] + PARAMS[4:]


class VolumeEvaluationTest(unittest.TestCase):

    def test_evaluate_matches_reference_triple_sum(self):
        for rational in (False, True):
            vol = wavy_volume(rational=rational)
            for prm in PARAMS + ((0.5, 0.5, 0.5), (0.123, 0.987, 0.5)):
                np.testing.assert_allclose(vol.evaluate(*prm), reference_point(vol, *prm), atol=1e-12,
                                           err_msg="rational=%s at %s" % (rational, prm))

    def test_affine_lattice_at_greville_points_is_the_identity_map(self):
        # Linear precision: poles at the Greville abscissae reproduce s = (u, v, w).
        counts, degrees = (5, 4, 6), (3, 2, 1)
        knots = [open_knots(n, p) for n, p in zip(counts, degrees)]
        greville = [np.array([sum(t[i + 1:i + p + 1]) / p for i in range(n)])
                    for t, n, p in zip(knots, counts, degrees)]
        P = np.stack(np.meshgrid(*greville, indexing="ij"), axis=-1)
        vol = S.Volume(P, np.ones(counts), *knots, *degrees)
        for prm in PARAMS:
            np.testing.assert_allclose(vol.evaluate(*prm), prm, atol=1e-15)

    def test_derivatives_match_finite_differences(self):
        vol = wavy_volume()
        for prm in INTERIOR:
            exact = vol.derivatives(*prm, order=2)
            self.assertEqual(exact.shape, (10, 3))
            for row, order in enumerate(DERIVATIVE_ORDERS):
                fd = fd_derivative(vol, prm, order)
                scale = 1.0 + np.abs(exact[row]).max()
                self.assertLess(np.abs(exact[row] - fd).max() / scale, 1e-6,
                                "row %d %s at %s" % (row, order, prm))

    def test_domain_and_spans(self):
        vol = wavy_volume()
        for d in range(3):
            self.assertEqual(vol.domain(d), (0.0, 1.0))
            spans = vol.spans(d)
            self.assertEqual(len(spans), vol.counts[d] - vol.degrees[d])
            self.assertEqual(spans[0][0], 0.0)
            self.assertEqual(spans[-1][1], 1.0)

    def test_bad_volumes_raise_value_errors(self):
        vol = wavy_volume()
        P, W, (ku, kv, kw) = vol.poles, vol.weights, vol.knots
        with self.assertRaises(ValueError):
            S.Volume(P[..., :2], W, ku, kv, kw, 2, 2, 3)  # not 3-D poles
        with self.assertRaises(ValueError):
            S.Volume(P, W[:, :, :-1], ku, kv, kw, 2, 2, 3)  # weights do not match
        with self.assertRaises(ValueError):
            S.Volume(P, -W, ku, kv, kw, 2, 2, 3)
        with self.assertRaises(ValueError):
            S.Volume(P, W, ku[:-1], kv, kw, 2, 2, 3)  # knot count
        with self.assertRaises(ValueError):
            vol.evaluate(0.5, 0.5)  # two parameters for a volume


class VolumeJacobianTest(unittest.TestCase):

    def test_columns_match_finite_differences(self):
        # Position and weight columns alike (∂s/∂p_ijk = N_ijk I, ∂s/∂w_ijk).
        vol = wavy_volume(counts=(3, 3, 4), degrees=(2, 1, 2))
        for prm in PARAMS:
            J = vol.jacobian(*prm)
            self.assertEqual(J.shape, (3, 4 * vol.ncp))
            Jfd = fd_jacobian(vol, prm)
            self.assertLess(np.abs(J - Jfd).max() / np.abs(Jfd).max(), 1e-7, "at %s" % (prm,))

    def test_weight_columns_are_not_trivial(self):
        # Guard for the test above: the weight columns carry real, varying values.
        vol = wavy_volume(counts=(3, 3, 4), degrees=(2, 1, 2))
        J = vol.jacobian(0.31, 0.77, 0.52)
        self.assertGreater(np.abs(J[:, 3::4]).max(), 1e-2)

    def test_J_p_is_s(self):  # eq. (6)
        vol = wavy_volume()
        for prm in PARAMS:
            s = vol.evaluate(*prm)
            np.testing.assert_allclose(vol.jacobian(*prm) @ vol.p, s, atol=1e-12 * (1 + np.abs(s).max()))

    def test_jacobians_of_parametric_derivatives(self):
        # J of s_u ... s_ww (terms 1..9) as finite differences of lower terms in u, v, w.
        vol = wavy_volume(counts=(3, 3, 4), degrees=(2, 2, 2))
        h = 1e-5
        lower = {1: (0, 0), 2: (0, 1), 3: (0, 2), 4: (1, 0), 5: (1, 1), 6: (1, 2), 7: (2, 1), 8: (2, 2),
                 9: (3, 2)}  # term: (term it derives from, parameter)
        for prm in INTERIOR:
            for term, (base, d) in lower.items():
                a, b = list(prm), list(prm)
                a[d] += h
                b[d] -= h
                fd = (vol.jacobian(*a, term=base) - vol.jacobian(*b, term=base)) / (2 * h)
                exact = vol.jacobian(*prm, term=term)
                self.assertLess(np.abs(fd - exact).max() / (1 + np.abs(exact).max()), 1e-6,
                                "term %d at %s" % (term, prm))
            # and each term's J maps p to that derivative
            D = vol.derivatives(*prm)
            for term in range(10):
                np.testing.assert_allclose(vol.jacobian(*prm, term=term) @ vol.p, D[term],
                                           atol=1e-10 * (1 + np.abs(D[term]).max()))


if __name__ == "__main__":
    unittest.main()
