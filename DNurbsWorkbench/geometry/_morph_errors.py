# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors of shape metamorphosis (``dn.morph``): each names the shape and the problem."""


class MorphError(ValueError):
    """The shapes cannot be morphed as asked."""


class NotClosedError(MorphError):
    """A shape is not one closed curve or wire."""


class NotPlanarError(MorphError):
    """A shape does not lie in a plane (or is degenerate, e.g. a straight line)."""


class PlanesNotParallelError(MorphError):
    """The shapes lie in planes that are not parallel."""
