# SPDX-License-Identifier: GPL-3.0-or-later
"""Exception types raised by the Part <-> NURBS array conversion.

All of them are ``ValueError`` subclasses, so callers that only care about
"bad input" can catch ``ValueError``.
"""


class ConversionError(ValueError):
    """Invalid arrays or geometry handed to the conversion."""


class UnsupportedGeometryError(ConversionError):
    """The geometry type has no exact NURBS form in this converter."""


class InexactConversionError(ConversionError):
    """An exact result is impossible (e.g. a trimming curve that would have
    to be re-approximated to live in the NURBS parameter space)."""
