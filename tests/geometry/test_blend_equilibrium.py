# SPDX-License-Identifier: GPL-3.0-or-later
"""The blend's direct static solve against the compiled solver: the Kronecker-built
stiffness equals the solver's assembled one (open and periodic bases, a periodic
basis starting at a joint knot), and the equilibrium equals Simulation.relax."""

import unittest

import numpy as np
import scipy.sparse as sp

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry import blend_equilibrium as be
from DNurbsWorkbench.geometry.blend_patch import joined_basis
from DNurbsWorkbench.geometry.dnurbs_blend import (V_DEGREE, blend_densities, blend_material,
                                                   relax_blend, section_basis)
from tests.geometry import corpus
from tests.geometry.test_dnurbs_blend import _patches


def _solver_stiffness(knots_u, periodic, count, vb, width):
    rng = np.random.default_rng(3)
    model = solver.Surface(rng.standard_normal((count, vb.count, 3)),
                           np.ones((count, vb.count)), knots_u, list(vb.knots), 5, V_DEGREE,
                           periodic_u=periodic)
    K = solver.matrices(model, blend_material(width, 0.5), weights="frozen", quadrature=6)[2]
    return sp.csr_matrix(K).toarray()[0::4, 0::4]          # the x dofs


class _WithSolver(unittest.TestCase):
    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")
        self.vb = section_basis()


class TestStiffness(_WithSolver):
    def check(self, knots_u, periodic):
        count = len(knots_u) - 1 if periodic else len(knots_u) - 6
        width = 4.0
        terms = be.stiffness_terms(be.gram_matrices(knots_u, 5, periodic),
                                   be.gram_matrices(list(self.vb.knots), V_DEGREE),
                                   *blend_densities(width, 0.5))
        ours = sum(c * sp.kron(A, B) for c, A, B in terms).toarray()
        theirs = _solver_stiffness(knots_u, periodic, count, self.vb, width)
        self.assertLess(np.abs(ours - theirs).max(), 1e-10 * np.abs(theirs).max())

    def test_open_basis_with_a_joint(self):
        self.check([0.0] * 6 + [2.0, 3.5, 5.0, 5.0, 5.0, 5.0, 5.0, 6.0, 8.0] + [9.0] * 6, False)

    def test_periodic_basis(self):
        self.check(list(np.linspace(0.0, 12.0, 15)), True)

    def test_periodic_basis_starting_at_a_joint(self):
        # a closed tangent chain: its first knot has multiplicity 5, which shifts the
        # pole numbering of a periodic basis
        self.check([0.0] * 5 + [2.0, 3.0, 5.0, 5.0, 5.0, 5.0, 5.0, 7.0, 8.0, 9.0, 10.0, 12.0],
                   True)


class TestEquilibrium(_WithSolver):
    def test_equals_the_solvers_relaxation(self):
        cases = {c.name: c for c in corpus.cases()}
        for continuity in ("G1", "G2"):
            for name in ("box_edge", "cylinder_rim", "corner_chain", "slot_rim"):
                with self.subTest(case=name, continuity=continuity):
                    chain, patches = _patches(cases[name], continuity)
                    closed = chain.closed and len(patches) > 1
                    joined = joined_basis(patches, closed)
                    direct, info = relax_blend(patches, joined, continuity, closed=closed)
                    relaxed, _ = relax_blend(patches, joined, continuity, closed=closed,
                                             use_solver=True)
                    self.assertEqual(info["solve"], "static")
                    scale = np.abs(relaxed).max()
                    self.assertLess(np.abs(direct - relaxed).max(), 1e-9 * scale)

    def test_singular_rows_are_reported(self):
        # the same row twice: the multipliers' system is singular
        net = np.zeros((8, 8, 3))
        net[:, :3] = 1.0
        terms = be.stiffness_terms(be.gram_matrices([0.0] * 6 + [1.0, 2.0] + [3.0] * 6, 5),
                                   be.gram_matrices(list(self.vb.knots), V_DEGREE),
                                   *blend_densities(2.0))
        row = np.zeros((2, 4 * 64))
        row[:, 4 * 3] = 1.0
        with self.assertRaises(be.NotSolvable):
            be.solve_static(terms, net, (0, 1, 2, 5, 6, 7), (sp.csr_matrix(row), np.zeros(2)))


if __name__ == "__main__":
    unittest.main()
