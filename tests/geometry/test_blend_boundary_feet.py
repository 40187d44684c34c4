# SPDX-License-Identifier: GPL-3.0-or-later
"""The Python ``boundary_errors`` on faces without a C++ evaluator (surfaces of
revolution and extrusion, B-spline faces), whose foot points come from Newton's
method started at the section's contact or at the previous foot, against the
same errors measured with OpenCASCADE's projection (GeomAPI_ProjectPointOnSurf)
for every foot point."""

import math
import unittest

from DNurbsWorkbench.geometry.continuity import normal_curvature
from DNurbsWorkbench.geometry.blend_patch import boundary_errors, build_patch
from DNurbsWorkbench.geometry.chain import ChainSource, build_chain
from DNurbsWorkbench.geometry.revolved import revolved_source
from tests.geometry import corpus

NAMES = ("revolution_rim", "bspline_face", "extrusion_top", "nurbs_box", "bspline_prism")


def _projected_errors(surface, t, sides, continuity, radius):
    """(gap, angle, r_dk) with OpenCASCADE's feet, or None where a foot is clamped
    to the face's parameter box (there the blend's boundary lies on the continued
    surface, which OpenCASCADE's projection does not reach)."""
    worst = [0.0, 0.0, 0.0]
    for v, face, curv in ((0.0, sides[0], sides[2]), (1.0, sides[1], sides[3])):
        x = surface.value(t, v)
        geometry = face.surface
        u, w = geometry.parameter(x)
        foot = geometry.value(u, w)
        fu, fv = geometry.getDN(u, w, 1, 0), geometry.getDN(u, w, 0, 1)
        r = x - foot
        if abs(r.dot(fu)) > 1e-9 * fu.Length or abs(r.dot(fv)) > 1e-9 * fv.Length:
            return None
        n_face = fu.cross(fv)
        n_face.normalize()
        n_face = n_face * face.sign
        su, sv = surface.getDN(t, v, 1, 0), surface.getDN(t, v, 0, 1)
        n_b = su.cross(sv)
        n_b.normalize()
        if n_b.dot(n_face) < 0:
            n_b = n_b * -1.0
        worst[0] = max(worst[0], r.Length)
        worst[1] = max(worst[1], math.atan2(n_b.cross(n_face).Length, n_b.dot(n_face)))
        if continuity == "G2":
            across = n_face.cross(su)
            across.normalize()
            k_face = curv((u, w), foot, across)
            # the blend's normal curvature across, by the independent seam checker
            k_blend = normal_curvature(surface, t, v, across, n_b, (su, sv))
            worst[2] = max(worst[2], radius * abs(k_face - k_blend))
    return worst


class TestNewtonFeet(unittest.TestCase):

    def test_against_projection(self):
        cases = {c.name: c for c in corpus.cases()}
        for name in NAMES:
            case = cases[name]
            for continuity in ("G1", "G2"):
                label = "%s %s" % (name, continuity)
                edge = case.edges[0]
                chain = build_chain(case.shape, edge, case.shape.getElement(edge), {})
                source = ChainSource(chain, case.radius, 0.9, continuity)
                periodic = chain.closed and len(chain.links) == 1
                if name == "revolution_rim":
                    source = revolved_source(source)
                    self.assertIsNotNone(source, label)
                link = chain.links[0]
                patch = build_patch(source, 0, link.s0, link.s1, periodic, continuity)
                params = list(patch.params) + ([patch.range[1]] if patch.closed else [])
                compared = 0
                for a, b in zip(params[:-1], params[1:]):
                    for t in (0.5 * (a + b), 0.3 * a + 0.7 * b):
                        sides = source.sides(t, 0)
                        got = boundary_errors(patch.surface, t, sides, continuity,
                                              case.radius, source.section(t, 0))
                        want = _projected_errors(patch.surface, t, sides, continuity,
                                                 case.radius)
                        if want is None:
                            continue
                        compared += 1
                        self.assertAlmostEqual(got[0], want[0], delta=1e-10, msg=label)
                        self.assertAlmostEqual(got[1], want[1], delta=1e-9, msg=label)
                        self.assertAlmostEqual(got[2], want[2], delta=1e-7, msg=label)
                self.assertGreater(compared, len(params) // 2, label)


if __name__ == "__main__":
    unittest.main()
