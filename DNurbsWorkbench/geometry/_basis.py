# SPDX-License-Identifier: GPL-3.0-or-later
"""Rational basis functions of a curve at many parameters, as a matrix, cached.

R[g, j] = R_j(v_g) (``term=0``) or its derivative R_j'(v_g) (``term=1``), read
from the solver's Jacobian (∂s/∂P_j = R_j, ∂s'/∂P_j = R_j'). Then points and
tangents at the parameters are ``R @ poles``: the frame computations of a
sweep evaluate the same trajectory basis many times (finite differences move
one control point at a time, which leaves the basis unchanged), so the
matrices are cached by knots, degree, weights and parameters.
"""

import numpy as np

_CACHE = {}
_CACHE_SIZE = 64


def rational_basis(curve, params, term=0):
    """(len(params), n) matrix of R_j (term 0) or R_j' (term 1) at ``params``."""
    params = np.ascontiguousarray(params, dtype=float)
    key = (curve.degree, curve.periodic, term, np.asarray(curve.knots).tobytes(),
           curve.weights.tobytes(), params.tobytes())
    found = _CACHE.get(key)
    if found is None:
        found = np.array([curve.jacobian(v, term=term)[0, 0::4] for v in params])
        if len(_CACHE) >= _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = found
    return found
