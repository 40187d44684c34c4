# SPDX-License-Identifier: GPL-3.0-or-later
"""The relaxed blend net: constraints held exactly, energy minimal, and equal to
the static solution computed independently from the assembled matrices."""

import unittest

import numpy as np
import scipy.sparse.linalg as spla

from DNurbsWorkbench import solver
from DNurbsWorkbench.geometry.blend_patch import build_patch, joined_basis
from DNurbsWorkbench.geometry.chain import ChainSource, build_chain
from DNurbsWorkbench.geometry.dnurbs_blend import (blend_system, fixed_rows, relax_blend,
                                                   section_basis)
from tests.geometry import corpus


def _patches(case, continuity):
    name = case.edges[0]
    chain = build_chain(case.shape, name, case.shape.getElement(name), {})
    source = ChainSource(chain, case.radius, 0.9, continuity)
    periodic = chain.closed and len(chain.links) == 1
    patches = [build_patch(source, i, link.s0, link.s1, periodic, continuity)
               for i, link in enumerate(chain.links)]
    return chain, patches


def _flat(net):
    """Net (count, nv, 3) -> p with unit weights (solver layout [x, y, z, w])."""
    p = np.ones((net.shape[0] * net.shape[1], 4))
    p[:, :3] = net.reshape(-1, 3)
    return p.ravel()


def _energy(K, p):
    return 0.5 * p @ (K @ p)


class TestRelaxedNet(unittest.TestCase):
    names = ("box_edge", "cylinder_rim", "bspline_face", "corner_chain")

    def setUp(self):
        if not solver.available():
            self.skipTest("solver not built")
        self.cases = {c.name: c for c in corpus.cases()}

    def systems(self, continuity):
        """(name, relaxed net, start net, G, q0, K) for each case."""
        for name in self.names:
            chain, patches = _patches(self.cases[name], continuity)
            closed = chain.closed and len(patches) > 1
            joined = joined_basis(patches, closed)
            relaxed, _ = relax_blend(patches, joined, continuity, closed=closed)
            model, cons, material, start = blend_system(patches, joined, continuity,
                                                        closed=closed)
            G, q0 = cons.reduce(weights="frozen")
            K = solver.matrices(model, material, weights="frozen")[2]
            yield name, relaxed, start, G, q0, K

    def test_matches_independent_static_solve(self):
        for continuity in ("G1", "G2"):
            for name, relaxed, start, G, q0, K in self.systems(continuity):
                with self.subTest(case=name, continuity=continuity):
                    # minimise 1/2 p^T K p over p = G q + q0: G^T K G q = -G^T K q0 (eq. 21)
                    q = spla.spsolve((G.T @ K @ G).tocsc(), -(G.T @ (K @ q0)))
                    direct = (G @ q + q0).reshape(-1, 4)[:, :3].reshape(relaxed.shape)
                    scale = np.abs(start).max()
                    self.assertLess(np.abs(direct - relaxed).max(), 1e-8 * scale)

    def test_constraints_and_minimality(self):
        rng = np.random.default_rng(7)
        for continuity in ("G1", "G2"):
            for name, relaxed, start, G, q0, K in self.systems(continuity):
                with self.subTest(case=name, continuity=continuity):
                    nv = start.shape[1]
                    held = list(fixed_rows(nv, continuity))
                    # the continuity rows are exactly the data
                    self.assertLess(np.abs(relaxed[:, held] - start[:, held]).max(), 1e-12 *
                                    np.abs(start).max())
                    p = _flat(relaxed)
                    e_min = _energy(K, p)
                    self.assertLessEqual(e_min, _energy(K, _flat(start)) * (1 + 1e-12))
                    # every admissible perturbation p + G dq raises the energy
                    for _ in range(5):
                        dq = rng.standard_normal(G.shape[1]) * 1e-3
                        self.assertGreater(_energy(K, p + G @ dq), e_min)

    def test_straight_edge_sections_are_all_the_same(self):
        # a box edge: every constraint is invariant along the edge, so is the minimum
        chain, patches = _patches(self.cases["box_edge"], "G2")
        joined = joined_basis(patches)
        relaxed, _ = relax_blend(patches, joined, "G2")
        from DNurbsWorkbench.geometry.blend_patch import surface_from_net
        from DNurbsWorkbench.geometry.dnurbs_blend import V_DEGREE
        vb = section_basis()
        surface = surface_from_net(relaxed, joined, vb.occ, V_DEGREE)
        lo, hi = patches[0].range
        for v in np.linspace(0, 1, 7):
            a = np.array(tuple(surface.value(lo + 0.3 * (hi - lo), v)))
            b = np.array(tuple(surface.value(lo + 0.7 * (hi - lo), v)))
            d = b - a
            self.assertLess(np.linalg.norm(d - d.dot([1, 0, 0]) * np.array([1, 0, 0])), 1e-9)


if __name__ == "__main__":
    unittest.main()
