# SPDX-License-Identifier: GPL-3.0-or-later
"""Polygons of trimming loops: each loop flattened to a deflection (chord error).

The material classification (CGAL, solver_cpp/src/trimming.cpp) works on these
polygons; the trimmed face keeps the exact curves. Every span of a piece is cut
into a few chords first (so that no span is skipped), then chords are halved in
parameter until the curve deviates from each by at most the deflection at its
quarter, middle and three-quarter points.
"""

import numpy as np

from ._trim_loops import parameter_range, part_curve

_START_CHORDS = 4   # per knot span
_MAX_HALVINGS = 40  # rounds of halving: far more than any deflection above 1e-15 x size needs


def loop_polygon(pieces, deflection):
    """Vertices (k, 2) of a closed loop of chained pieces, the closing vertex not repeated."""
    parts = [piece_polygon(piece, deflection)[:-1] for piece in pieces]
    return np.vstack(parts)


def piece_polygon(piece, deflection):
    """Vertices (k, 2) along one piece, both ends included."""
    curve = part_curve(piece)
    first, last = parameter_range(piece)
    knots = np.unique(np.clip(piece["knots"], first, last))
    t = np.unique(np.concatenate([np.linspace(a, b, _START_CHORDS + 1)
                                  for a, b in zip(knots[:-1], knots[1:])]))
    points = _values(curve, t)
    pending = np.ones(len(t) - 1, dtype=bool)
    for _ in range(_MAX_HALVINGS):
        chords = np.flatnonzero(pending)
        if not chords.size:
            break
        a, b = t[chords], t[chords + 1]
        middle = _values(curve, 0.5 * (a + b))
        deviation = np.maximum.reduce([
            _distance_to_chord(_values(curve, 0.75 * a + 0.25 * b), points[chords], points[chords + 1]),
            _distance_to_chord(middle, points[chords], points[chords + 1]),
            _distance_to_chord(_values(curve, 0.25 * a + 0.75 * b), points[chords], points[chords + 1])])
        split = deviation > deflection
        pending[chords[~split]] = False
        # Halve the chords that deviate: both halves stay pending.
        t = np.insert(t, chords[split] + 1, 0.5 * (a + b)[split])
        points = np.insert(points, chords[split] + 1, middle[split], axis=0)
        pending = np.insert(pending, chords[split], True)
    if piece["knots"][0] == piece["knots"][piece["degree"]]:
        points[0] = piece["poles"][0]  # exact joints where the ends are clamped
    if piece["knots"][-1] == piece["knots"][len(piece["knots"]) - piece["degree"] - 1]:
        points[-1] = piece["poles"][-1]
    return points


def _values(curve, params):
    """Points (k, 2) of a Part 2D curve at params (k,)."""
    out = np.empty((len(params), 2))
    for i, t in enumerate(params):
        q = curve.value(float(t))
        out[i] = q.x, q.y
    return out


def _distance_to_chord(points, a, b):
    """Distances (k,) of points from the lines through a and b (rows)."""
    chord = b - a
    length = np.hypot(chord[:, 0], chord[:, 1])
    offset = points - a
    cross = np.abs(chord[:, 0] * offset[:, 1] - chord[:, 1] * offset[:, 0])
    degenerate = length == 0.0
    return np.where(degenerate, np.hypot(offset[:, 0], offset[:, 1]),
                    cross / np.where(degenerate, 1.0, length))


def signed_area(polygon):
    """Shoelace area of a closed polygon (k, 2): > 0 when counter-clockwise."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
