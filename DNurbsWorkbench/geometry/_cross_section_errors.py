# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors of cross-section design (generators, sweeps, swings).

Both are ``ValueError`` subclasses, so callers that only care about bad input
catch ``ValueError``; features report them as one line.
"""


class GeneratorError(ValueError):
    """A generator curve cannot be used: zero length, not connected, self-intersecting,
    open where a closed curve is needed, out of its plane, ..."""


class CrossSectionError(ValueError):
    """Valid generators that cannot give the requested surface or solid, or whose
    equilibrium under the given springs and constraints does not exist."""
