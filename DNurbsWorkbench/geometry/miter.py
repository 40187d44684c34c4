# SPDX-License-Identifier: GPL-3.0-or-later
"""Mitred corners: two rounded edges of one kind meeting a sharp edge.

At a vertex with faces T, F, S where the edges T/F and T/S are rounded and F/S
is not (the top edges of a box meeting a vertical edge; a pocket's floor edges
meeting its wall corner), the sharp edge must end somewhere: the two blends run
on past the vertex and cut each other (as Part Fillet does).  The cut curve
runs from p_T, where the blends' contact curves on T cross (both blends are
tangent to T there, so the miter fades out), to P on F/S, where their contact
curves on F and S reach the sharp edge; below P the sharp edge stays.

When F/S is of the other kind (two convex blends on the outer edges of an L
meeting its sharp concave inner edge; two concave blends round the base of a
block meeting its sharp convex vertical edge) p_T lies past the vertex: the
blends are built longer there (EdgeEnd.beyond) and the cut is traced from P,
since at p_T the blends touch and give Newton's method no slope.

The cut is computed on the first blend (EndCut, with its end on T fixed at p_T:
the blends touch tangentially there) and the very same edge trims the second.
Where the two contact curves reach the sharp edge at different points the
corner needs more than a miter: refused.
"""

from dataclasses import dataclass

import numpy as np
import Part

from .end_trim import EndCut
from .errors import RoundError
from .vec3 import norm, vec


@dataclass
class MiterCut:
    """The cut shared by two blends at a vertex."""
    edge: object            # Part.Edge on the first blend's surface
    point_t: np.ndarray     # p_T (3,)
    point_p: np.ndarray     # P on the sharp edge (3,)


def _side_on(blend, which, face):
    """v (0.0 or 1.0) of the blend's boundary on ``face`` at chain end ``which``."""
    link = blend.chain.links[0 if which == 0 else -1]
    for side in (0, 1):
        if link.faces[side].isSame(face):
            return float(side)
    raise RoundError("the mitred blends do not share a face", blend.name)


def _crossing(s1, v1, t1, s2, v2, t2, tol=1e-12, max_iter=50):
    """(t1, t2) where the isolines v = v1 of ``s1`` and v = v2 of ``s2`` cross
    (Gauss-Newton on |s1(t1, v1) - s2(t2, v2)|^2)."""
    x = np.array([t1, t2], dtype=float)
    for _ in range(max_iter):
        r = vec(s1.value(x[0], v1)) - vec(s2.value(x[1], v2))
        J = np.column_stack((vec(s1.getDN(x[0], v1, 1, 0)), -vec(s2.getDN(x[1], v2, 1, 0))))
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        x += step
        if norm(step) < tol * max(1.0, norm(x)):
            break
    gap = norm(vec(s1.value(x[0], v1)) - vec(s2.value(x[1], v2)))
    return x, gap


def _nearest_on_isoline(surface, v, point, t, max_iter=50):
    """(t, distance) of the point of the isoline v nearest ``point``."""
    for _ in range(max_iter):
        d = vec(surface.value(t, v)) - point
        du = vec(surface.getDN(t, v, 1, 0))
        step = -d.dot(du) / du.dot(du)
        t += step
        if abs(step) < 1e-14 * max(1.0, abs(t)):
            break
    return t, norm(vec(surface.value(t, v)) - point)


def miter_cut(meeting, blends, face_t):
    """MiterCut between the two blends at ``meeting`` (kind "miter"); the blends'
    surfaces are built, ``face_t`` is the face both are tangent to."""
    (e1, e2) = meeting.ends
    b1, b2 = blends[e1.index], blends[e2.index]
    v1 = _side_on(b1, e1.which, face_t)
    v2 = _side_on(b2, e2.which, face_t)
    s_vertex1 = 0.0 if e1.which == 0 else b1.chain.length
    s_vertex2 = 0.0 if e2.which == 0 else b2.chain.length
    (t1, t2), gap = _crossing(b1.surface, v1, s_vertex1, b2.surface, v2, s_vertex2)
    if gap > 1e-9:
        raise RoundError("the contact curves of %s and %s on their common face do not cross"
                         % (b1.name, b2.name), meeting.name)
    point_t = vec(b1.surface.value(t1, v1))
    try:
        # start at P's end (near the vertex's section) and march towards p_T (fixed)
        cut = EndCut(b1.surface, Part.Face(b2.surface), s_vertex1, fixed={v1: t1})
    except ArithmeticError as exc:
        raise RoundError("the blends of %s and %s cannot be mitred (%s)"
                         % (b1.name, b2.name, exc), meeting.name) from None
    far = 1.0 - v1
    t_far = cut.t1 if far == 1.0 else cut.t0
    point_p = vec(b1.surface.value(t_far, far))
    # the second blend's contact curve on its other face must reach the same point
    _, miss = _nearest_on_isoline(b2.surface, 1.0 - v2, point_p, t2)
    if miss > 1e-7:
        raise RoundError("the blends of %s and %s reach the sharp edge here %.2g mm apart; a "
                         "mitred corner needs them to meet on it (select the third edge too, "
                         "for a corner patch)" % (b1.name, b2.name, miss), meeting.name)
    return MiterCut(cut.edge, point_t, point_p)


def keep_direction(blend, which, edge):
    """(3,) along the blend into its kept part, at the middle of the cut ``edge``."""
    t = 0.5 * (edge.FirstParameter + edge.LastParameter)
    u, v = blend.surface.parameter(edge.valueAt(t))
    s_u = vec(blend.surface.getDN(u, v, 1, 0))
    return s_u if which == 0 else -s_u
