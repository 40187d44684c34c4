# SPDX-License-Identifier: GPL-3.0-or-later
"""The exact NURBS arrays of a generator curve, from an edge, a wire or a Part curve.

A chain of edges becomes one NURBS curve with no approximation: every piece is
converted exactly (convert.curve_arrays), raised to the chain's highest degree
(knot-preserving degree elevation, exact), its weights scaled by a constant
(which does not change a rational curve) so that the weights agree at each
joint, and the knot vectors are concatenated with a knot of multiplicity
``degree`` at each joint (a C0 joint; smoother joints stay as smooth as the
pieces were). A closed chain or closed edge becomes a periodic curve
(OpenCASCADE's setPeriodic on the closed clamped curve, exact).

The parameter is then mapped affinely onto [0, 1] (exact: only the knots
change), so that springs and constraints on any generator use u in [0, 1].

Arrays: ``poles`` (n, 3), ``weights`` (n,), ``knots`` (solver convention:
n + degree + 1 values, or n + 1 if periodic), ``degree``, ``periodic``.
"""

import numpy as np

import FreeCAD  # noqa: F401  (Part needs FreeCAD first)
import Part

from .. import convert
from ._cross_section_errors import GeneratorError

SOLVER_MAX_DEGREE = 5
ZERO_LENGTH = 1e-7  # mm: OpenCASCADE's Precision::Confusion
JOIN_TOLERANCE = 1e-6  # relative to the chain's size: ends closer than this meet


def generator_arrays(source, name, closed=None):
    """Exact arrays of ``source`` over u in [0, 1].

    Parameters
    ----------
    source : Part.Edge, Part.Wire, Part.Shape with edges, list of Part.Edge, or a Part curve
    name : str
        How messages name the generator ("profile Sketch.Edge1").
    closed : bool or None
        None: closed (periodic) when the curve's ends meet. True: it must be
        closed. False: keep it open (a closed non-periodic curve stays clamped).
    """
    edges = _edges_of(source, name)
    size = max(e.BoundBox.DiagonalLength for e in edges)
    for k, edge in enumerate(edges):
        _check_length(edge, name if len(edges) == 1 else "%s (edge %d)" % (name, k + 1))
    if len(edges) == 1:
        arrays = _edge_arrays(edges[0], name)
    else:
        arrays = _join(_chain(edges, name, size), name, size)
    arrays = _close_or_keep(arrays, name, closed, size)
    return _normalized(arrays)


# --- input --------------------------------------------------------------------------

def _edges_of(source, name):
    if isinstance(source, Part.Edge):
        return [source]
    if isinstance(source, Part.Wire):
        return list(source.OrderedEdges)
    if isinstance(source, Part.Shape):
        if source.isNull() or not source.Edges:
            raise GeneratorError("%s: the shape has no edges" % name)
        return list(source.Edges)
    if isinstance(source, (list, tuple)):
        if not source or not all(isinstance(e, Part.Edge) for e in source):
            raise GeneratorError("%s: expected a non-empty list of Part.Edge" % name)
        return list(source)
    if isinstance(source, _curve_base()):
        try:
            return [source.toShape()]
        except Part.OCCError as error:
            raise GeneratorError("%s: cannot make an edge of this curve (%s)" % (name, error)) from None
    raise GeneratorError("%s: expected a Part.Edge, Part.Wire or Part curve, got %s"
                         % (name, type(source).__name__))


def _curve_base():
    return next(c for c in Part.Line.__mro__ if c.__name__ == "Curve")


def _check_length(edge, name):
    if edge.Degenerated:
        raise GeneratorError("%s is a degenerated edge (a point), not a curve" % name)
    length = edge.Length
    if not length > ZERO_LENGTH:
        raise GeneratorError("%s has zero length (%.3g mm): a generator must be a curve" % (name, length))


def _edge_arrays(edge, name):
    try:
        return convert.curve_arrays(edge, max_degree=SOLVER_MAX_DEGREE)
    except convert.ConversionError as error:
        raise GeneratorError("%s: %s" % (name, error)) from None


# --- chains of edges ----------------------------------------------------------------

def _chain(edges, name, size):
    """The pieces' arrays in chain order, each oriented along the chain, clamped."""
    pieces = [_clamped(_edge_arrays(e, "%s (edge %d)" % (name, k + 1)), name, k)
              for k, e in enumerate(edges)]
    tol = JOIN_TOLERANCE * max(1.0, size)
    order = [0]
    ends = [pieces[0]["poles"][0], pieces[0]["poles"][-1]]
    flips = {0: False}
    left = set(range(1, len(pieces)))
    while left:
        found = None
        for k in sorted(left):
            first, last = pieces[k]["poles"][0], pieces[k]["poles"][-1]
            for at_end, flip, point in ((True, False, first), (True, True, last),
                                        (False, True, first), (False, False, last)):
                joint = ends[1] if at_end else ends[0]
                if np.linalg.norm(point - joint) <= tol:
                    found = (k, at_end, flip)
                    break
            if found:
                break
        if found is None:
            raise GeneratorError("%s: its %d edges do not form one connected chain"
                                 % (name, len(pieces)))
        k, at_end, flip = found
        left.discard(k)
        flips[k] = flip
        piece = _reversed(pieces[k]) if flip else pieces[k]
        if at_end:
            order.append(k)
            ends[1] = piece["poles"][-1]
        else:
            order.insert(0, k)
            ends[0] = piece["poles"][0]
    return [_reversed(pieces[k]) if flips[k] else pieces[k] for k in order]


def _clamped(arrays, name, k):
    if arrays["periodic"]:
        raise GeneratorError("%s: edge %d is a closed curve on its own; a chain of edges cannot "
                             "contain it" % (name, k + 1))
    p, t = arrays["degree"], np.asarray(arrays["knots"])
    if np.all(t[:p + 1] == t[0]) and np.all(t[-p - 1:] == t[-1]):
        return arrays
    curve = convert.make_bspline_curve(**arrays)
    a, b = t[p], t[len(arrays["poles"])]
    curve.segment(a, b)  # OpenCASCADE clamps the segment's ends (exact)
    return convert.curve_arrays(curve, max_degree=SOLVER_MAX_DEGREE)


def _reversed(arrays):
    t = np.asarray(arrays["knots"], dtype=float)
    return dict(arrays, poles=arrays["poles"][::-1].copy(), weights=arrays["weights"][::-1].copy(),
                knots=(t[0] + t[-1]) - t[::-1])


def _elevated(arrays, degree):
    if arrays["degree"] == degree:
        return arrays
    curve = convert.make_bspline_curve(**arrays)
    curve.increaseDegree(degree)
    return convert.curve_arrays(curve, max_degree=SOLVER_MAX_DEGREE)


def _join(pieces, name, size):
    """One clamped curve through the oriented, clamped pieces (exact)."""
    degree = max(a["degree"] for a in pieces)
    pieces = [_elevated(a, degree) for a in pieces]
    poles = [pieces[0]["poles"]]
    weights = [pieces[0]["weights"]]
    knots = list(pieces[0]["knots"][:-1])  # drop one end copy: the joint keeps `degree`
    for piece in pieces[1:]:
        t = np.asarray(piece["knots"], dtype=float)
        shift = knots[-1] - t[0]
        scale = weights[-1][-1] / piece["weights"][0]
        poles.append(piece["poles"][1:])
        weights.append(piece["weights"][1:] * scale)
        knots.extend(t[degree + 1:-1] + shift)
    knots.append(knots[-1])
    return {"poles": np.concatenate(poles), "weights": np.concatenate(weights),
            "knots": np.array(knots), "degree": degree, "periodic": False}


# --- closing and normalizing --------------------------------------------------------

def _close_or_keep(arrays, name, closed, size):
    if arrays["periodic"]:
        if closed is False:
            raise GeneratorError("%s is a closed periodic curve; it cannot be used as an open one"
                                 % name)
        return arrays
    gap = float(np.linalg.norm(arrays["poles"][0] - arrays["poles"][-1]))
    meets = gap <= JOIN_TOLERANCE * max(1.0, size) and _clamped_ends(arrays)
    if closed is None:
        closed = meets
    if not closed:
        return arrays
    if not meets:
        raise GeneratorError("%s is open (its ends are %.4g mm apart); a closed curve is needed here"
                             % (name, gap))
    poles = arrays["poles"].copy()
    poles[-1] = poles[0]
    curve = convert.make_bspline_curve(**dict(arrays, poles=poles))
    curve.setPeriodic()  # exact for a closed clamped curve: the seam keeps its continuity
    return convert.curve_arrays(curve, max_degree=SOLVER_MAX_DEGREE)


def _clamped_ends(arrays):
    p, t = arrays["degree"], np.asarray(arrays["knots"])
    return bool(np.all(t[:p + 1] == t[0]) and np.all(t[-p - 1:] == t[-1]))


def _normalized(arrays):
    """The same curve with its domain mapped onto [0, 1] (affine, exact)."""
    t = np.asarray(arrays["knots"], dtype=float)
    p, n = arrays["degree"], len(arrays["poles"])
    a, b = (t[0], t[-1]) if arrays["periodic"] else (t[p], t[n])
    return dict(arrays, knots=(t - a) / (b - a))  # a -> 0 and b -> 1 exactly
