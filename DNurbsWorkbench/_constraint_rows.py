# SPDX-License-Identifier: GPL-3.0-or-later
"""Linear constraint rows for boundaries, continuity and seams (§5.2).

Every row is linear in the control-point positions with the weights that
enter it held (the builder also holds those weights, so the rows stay exact
while the others move). Rows are lists of (global dof, coefficient) with a
right-hand side b: Σ a p + b = 0.

Boundary sides of a surface (poles (nu, nv), row-major index i*nv + j):
``"u0"``/``"u1"`` are the rows i = 0 / nu-1 (curves along v at the ends of
the u domain), ``"v0"``/``"v1"`` the columns j = 0 / nv-1.
"""

import numpy as np

SIDES = ("u0", "u1", "v0", "v1")
_TERMS = {0: 0, 1: 2, 2: 5}          # cross derivative order -> term index along v
_TERMS_U = {0: 0, 1: 1, 2: 3}        # ... along u


def check_side(model, side):
    if model.dim != 2:
        raise ValueError("boundary constraints need a surface model")
    if side not in SIDES:
        raise ValueError("side: must be one of %s, got %r" % (", ".join(SIDES), side))
    d_cross = 0 if side[0] == "u" else 1
    if model._m.periodic(d_cross):
        raise ValueError("side %s: the surface is periodic across it, so it has no boundary there" % side)


def along(side):
    """The parameter index running along the boundary."""
    return 1 if side[0] == "u" else 0


def edge_value(model, side):
    d = 0 if side[0] == "u" else 1
    a, b = model.domain(d)
    return a if side[1] == "0" else b


def greville(model, d):
    """Greville abscissae of parameter d: a unisolvent set of sample sites."""
    m = model._m
    p, n = m.degree(d), m.count(d)
    t = np.array(m.knots(d))
    if not m.periodic(d):
        return np.array([t[i + 1:i + p + 1].mean() for i in range(n)])
    # Periodic: n sites spread over one period.
    return t[0] + (np.arange(n) + 0.5) * (t[n] - t[0]) / n


def params_on(side, t, edge):
    return (edge, t) if side[0] == "u" else (t, edge)


def sign_into(side):
    """+1 if the cross parameter grows into the surface from this side."""
    return 1.0 if side[1] == "0" else -1.0


def derivative_rows(model, offset, params, term):
    """Rows of ∂^term s(params) = value, linear in positions: (entries x3, value (3,)).

    Returns (rows, value, cps): rows[x] = [(dof, coeff)], the current value of
    the derivative, and the control points involved (their weights enter).
    """
    cp, R, _Wc, s = model._m.local_jacobian(list(params), 2)
    rows = [[(int(offset + 4 * c + x), float(R[i, term])) for i, c in enumerate(cp)] for x in range(3)]
    return rows, np.array(s[term]), list(cp)


def cross_term(side, order):
    return (_TERMS if side[0] == "v" else _TERMS_U)[order]


def rows_of_point_function(model, offset, side, order, targets_fn, samples=None):
    """Rows making the order-th cross derivative at each sample equal targets_fn(i, value, t)."""
    d_along = along(side)
    ts = greville(model, d_along) if samples is None else np.asarray(samples, float)
    edge = edge_value(model, side)
    term = cross_term(side, order)
    out_rows, out_b, cps = [], [], set()
    for i, t in enumerate(ts):
        rows, value, cp = derivative_rows(model, offset, params_on(side, t, edge), term)
        cps.update(cp)
        for x in range(3):
            target = targets_fn(i, t, value)
            if target is None:
                continue
            out_rows.append(rows[x])
            out_b.append(-float(target[x]))
    return out_rows, out_b, cps


def dotted_row(rows, n):
    """The row of n · (vector whose components are `rows`)."""
    out = []
    for x in range(3):
        out += [(dof, c * n[x]) for dof, c in rows[x]]
    return out


def matching_rows(ma, off_a, side_a, mb, off_b, side_b, order, reverse=False):
    """∂^j s_a = (±1)^j ∂^j s_b (j = order) at the boundary samples of side_a.

    The boundary parameter of b runs the same way as a's unless reverse; the
    cross parameters point into each patch, so derivatives of odd order match
    with a sign flip when both point inward from a shared edge.
    """
    da, db = along(side_a), along(side_b)
    ka, kb = ma._m, mb._m
    if ka.degree(da) != kb.degree(db) or ka.count(da) != kb.count(db):
        raise ValueError("continuity: the two boundaries do not have the same degree and number of poles")
    ta = np.array(ka.knots(da))
    tb = np.array(kb.knots(db))
    if ta.size != tb.size:
        raise ValueError("continuity: the boundary knot vectors differ")
    # Normalized knots must agree (the bases along the boundary coincide).
    sa = (ta - ta[0]) / (ta[-1] - ta[0])
    sb = (tb - tb[0]) / (tb[-1] - tb[0])
    if reverse:
        sb = 1.0 - sb[::-1]
    if np.abs(sa - sb).max() > 1e-12:
        raise ValueError("continuity: the boundary knot vectors differ (the bases along the edge must match)")
    ga = greville(ma, da)
    (a0, a1), (b0, b1) = ma.domain(da), mb.domain(db)
    ea, eb = edge_value(ma, side_a), edge_value(mb, side_b)
    term_a, term_b = cross_term(side_a, order), cross_term(side_b, order)
    # Scale: derivative with respect to a common arc parameter across the edge
    # is the user's business; here both cross directions are taken as they are.
    flip = (sign_into(side_a) * sign_into(side_b) * -1.0) ** order
    rows, b, cps = [], [], set()
    for t in ga:
        s = (t - a0) / (a1 - a0)
        tb_ = b0 + (1.0 - s if reverse else s) * (b1 - b0)
        ra, _va, ca = derivative_rows(ma, off_a, params_on(side_a, t, ea), term_a)
        rb, _vb, cb = derivative_rows(mb, off_b, params_on(side_b, tb_, eb), term_b)
        cps.update((0, c) for c in ca)
        cps.update((1, c) for c in cb)
        for x in range(3):
            rows.append(ra[x] + [(dof, -flip * c) for dof, c in rb[x]])
            b.append(0.0)
    return rows, b, cps
