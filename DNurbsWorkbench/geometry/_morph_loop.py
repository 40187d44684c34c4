# SPDX-License-Identifier: GPL-3.0-or-later
"""A closed planar shape as one periodic NURBS curve on [0, 1] (the morph's v direction).

Input: a closed ``Part.Edge``, a closed ``Part.Wire`` (a sketch's or a face's profile) or a
shape holding exactly one of them. A single periodic edge (circle, ellipse, periodic
B-spline) is copied. A wire's edges are converted exactly (``convert.curve_arrays``),
oriented head to tail, raised to a common degree, and joined with C0 knots (multiplicity =
degree) at the vertices; each edge gets an equal share of [0, 1] (``"edges"``, so that edge
k of one shape corresponds to edge k of another) or a share proportional to its length
(``"length"``). The parameter 0 is the start of the first edge of ``wire.OrderedEdges``.
"""

from dataclasses import dataclass

import numpy as np
import Part

from .. import convert
from ._morph_errors import MorphError, NotClosedError

PARAMETRIZATIONS = ("edges", "length")


@dataclass
class Loop:
    """Periodic NURBS on [0, 1]: poles (n, 3), weights (n,), knots (n + 1,) the flat knots
    of one period in the solver convention (knots[0] = 0, knots[n] = 1), degree."""

    poles: np.ndarray
    weights: np.ndarray
    knots: np.ndarray
    degree: int

    @property
    def count(self):
        return len(self.poles)

    def to_part(self):
        return convert.make_bspline_curve(self.poles, self.weights, self.knots, self.degree,
                                          periodic=True)

    @classmethod
    def from_arrays(cls, a):
        """From periodic ``convert`` arrays on any period: the knots are mapped to [0, 1]."""
        if not a["periodic"]:
            raise MorphError("internal: expected a periodic curve")
        k = np.asarray(a["knots"], float)
        knots = (k - k[0]) / (k[-1] - k[0])
        knots[0], knots[-1] = 0.0, 1.0
        return cls(np.array(a["poles"], float), np.array(a["weights"], float), knots,
                   int(a["degree"]))

    @classmethod
    def from_part(cls, curve):
        return cls.from_arrays(convert.curve_arrays(curve))

    def values(self, params):
        """Points (k, 3) at the parameters (k,) in [0, 1]."""
        curve = self.to_part()
        return np.array([tuple(curve.value(float(v))) for v in params])


def profile_loop(shape, name, parametrization="edges"):
    """The closed planar profile ``shape`` (Edge, Wire, or a shape with one wire) as a Loop."""
    if parametrization not in PARAMETRIZATIONS:
        raise MorphError(f"parametrization must be one of {PARAMETRIZATIONS}, "
                         f"got {parametrization!r}")
    edges = profile_edges(shape, name)
    if len(edges) == 1:
        a = _arrays(edges[0], name)
        if a["periodic"]:
            loop = Loop.from_arrays(a)
            first, last = edges[0].ParameterRange
            k = convert.curve_arrays(edges[0])["knots"]
            start = (first - k[0]) / (k[-1] - k[0])
            return shifted(loop, start % 1.0) if abs(start) > 1e-12 else loop
    return _chain(edges, name, parametrization)


def profile_edges(shape, name):
    """The edges of the one closed wire (or closed edge) in ``shape``, in wire order."""
    if isinstance(shape, Part.Edge):
        if not shape.isClosed():
            gap = shape.firstVertex().Point.distanceToPoint(shape.lastVertex().Point)
            raise NotClosedError(f"{name} is not closed (its ends are {gap:.4g} mm apart)")
        return [shape]
    if not isinstance(shape, Part.Shape) or shape.isNull():
        raise MorphError(f"{name} must be a closed edge, wire or sketch profile, "
                         f"got {type(shape).__name__}")
    if isinstance(shape, Part.Wire):
        wire = shape
    elif isinstance(shape, Part.Face):
        wire = shape.OuterWire
    elif len(shape.Wires) == 1:
        wire = shape.Wires[0]
    elif not shape.Wires and len(shape.Edges) == 1:
        return profile_edges(shape.Edges[0], name)
    else:
        raise MorphError(f"{name} must hold one closed profile; it has {len(shape.Wires)} "
                         f"wires and {len(shape.Edges)} edges")
    if not wire.isClosed():
        ends = [v for v in wire.Vertexes if sum(v.isSame(w) for e in wire.Edges
                                               for w in e.Vertexes) == 1]
        gap = ends[0].Point.distanceToPoint(ends[1].Point) if len(ends) == 2 else float("nan")
        raise NotClosedError(f"{name} is not closed (its open ends are {gap:.4g} mm apart)")
    return list(wire.OrderedEdges)


def _arrays(edge, name, curve=None):
    try:
        return convert.curve_arrays(edge if curve is None else curve,
                                    max_degree=convert.SOLVER_MAX_DEGREE)
    except convert.ConversionError as error:
        raise MorphError(f"{name}: {error}") from None


# --- joining a wire's edges ----------------------------------------------------------

def _chain(edges, name, parametrization):
    pieces = [_clamped(_arrays(e, name), name) for e in edges]
    _orient(pieces, name)
    degree = max(p["degree"] for p in pieces)
    pieces = [_elevated(p, degree, name) for p in pieces]
    if parametrization == "length":
        lengths = np.array([e.Length for e in edges])
        shares = np.concatenate([[0.0], np.cumsum(lengths) / lengths.sum()])
    else:
        shares = np.linspace(0.0, 1.0, len(pieces) + 1)
    _match_end_weights(pieces, name)
    poles, weights, knots = [], [], []
    for k, p in enumerate(pieces):
        t = np.asarray(p["knots"], float)
        a, b = t[0], t[-1]
        mapped = shares[k] + (t - a) / (b - a) * (shares[k + 1] - shares[k])
        poles.extend(p["poles"][:-1])
        weights.extend(p["weights"][:-1])
        knots.extend([shares[k]] * degree + list(mapped[degree + 1:-(degree + 1)]))
    knots.append(1.0)
    return Loop(np.array(poles), np.array(weights), np.array(knots), degree)


def _clamped(a, name):
    """A non-periodic piece with end knots of multiplicity degree + 1 (interpolated ends)."""
    if a["periodic"]:
        raise MorphError(f"{name}: a closed periodic edge inside a wire of several edges")
    d, t = a["degree"], np.asarray(a["knots"])
    if np.all(t[:d + 1] == t[0]) and np.all(t[-(d + 1):] == t[-1]):
        return a
    curve = convert.make_bspline_curve(a["poles"], a["weights"], t, d)
    curve.segment(float(t[d]), float(t[-d - 1]))
    return convert.curve_arrays(curve)


def _reversed(a):
    t = np.asarray(a["knots"], float)
    return dict(a, poles=a["poles"][::-1].copy(), weights=a["weights"][::-1].copy(),
                knots=(t[0] + t[-1]) - t[::-1])


def _orient(pieces, name):
    """Reverse pieces in place so that each ends where the next starts."""
    def gap(p, q):
        return np.linalg.norm(p["poles"][-1] - q["poles"][0])

    size = max(np.ptp(np.vstack([p["poles"] for p in pieces]), axis=0).max(), 1.0)
    if len(pieces) > 1:
        first, second = pieces[0], pieces[1]
        best = min((gap(f, s), fr) for fr, f in ((False, first), (True, _reversed(first)))
                   for s in (second, _reversed(second)))
        if best[1]:
            pieces[0] = _reversed(first)
    for k in range(1, len(pieces)):
        if gap(pieces[k - 1], _reversed(pieces[k])) < gap(pieces[k - 1], pieces[k]):
            pieces[k] = _reversed(pieces[k])
    for k in range(len(pieces)):
        p, q = pieces[k], pieces[(k + 1) % len(pieces)]
        if gap(p, q) > 1e-6 * size:
            raise NotClosedError(f"{name}: edges {k + 1} and {(k + 1) % len(pieces) + 1} do not "
                                 f"meet ({gap(p, q):.4g} mm apart)")
        joint = 0.5 * (p["poles"][-1] + q["poles"][0])  # the shared vertex
        p["poles"][-1] = joint
        q["poles"][0] = joint


def _elevated(a, degree, name):
    if a["degree"] == degree:
        return dict(a, poles=np.array(a["poles"], float), weights=np.array(a["weights"], float))
    curve = convert.make_bspline_curve(a["poles"], a["weights"], a["knots"], a["degree"])
    curve.increaseDegree(degree)
    return _arrays(None, name, curve)


def _match_end_weights(pieces, name):
    """Scale each piece's weights (a rational curve is unchanged by a common factor) so that
    the weights agree at every vertex; the loop must close with a factor of 1."""
    for k in range(1, len(pieces)):
        pieces[k]["weights"] = pieces[k]["weights"] * (pieces[k - 1]["weights"][-1]
                                                       / pieces[k]["weights"][0])
    ratio = pieces[-1]["weights"][-1] / pieces[0]["weights"][0]
    if abs(ratio - 1.0) > 1e-12:
        raise MorphError(f"{name}: its rational edges have end weights that do not agree around "
                         f"the loop (ratio {ratio:.6g}); convert the profile to a single B-spline "
                         "first")


# --- re-parametrizing a loop -------------------------------------------------------

def shifted(loop, s):
    """The same curve with its origin moved to parameter s in (0, 1): new(v) = old(v + s)."""
    s = float(s) % 1.0
    if s < 1e-14 or s > 1.0 - 1e-14:
        return loop
    curve = loop.to_part()
    if not np.any(np.abs(loop.knots - s) < 1e-14):
        curve.insertKnot(s, 1, 0.0)
    a = Loop.from_part(curve)
    n, k = a.count, a.knots[:-1]
    m0 = int(np.sum(k == k[0]))
    r = int(np.argmin(np.abs(k - s)))
    while r > 0 and k[r - 1] == k[r]:
        r -= 1
    m = int(np.sum(k == k[r]))
    s = k[r]
    # The span that starts at the last copy of knots[0] is influenced by poles 0..degree
    # (docs/conversion.md): rolling the knots to start at s rolls the poles by r + m - m0.
    knots = np.concatenate([k[r:] - s, k[:r] + 1.0 - s, [1.0]])
    roll = (r + m - m0) % n
    return Loop(np.roll(a.poles, -roll, axis=0), np.roll(a.weights, -roll), knots, a.degree)


def reversed_loop(loop):
    """The same curve run backwards: new(v) = old(1 - v)."""
    curve = loop.to_part()
    curve.reverse()
    return Loop.from_part(curve)
