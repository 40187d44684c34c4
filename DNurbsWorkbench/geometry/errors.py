# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors raised by the geometry functions, with messages a designer can act on."""


class RoundError(ValueError):
    """Rounding is impossible as asked.

    ``element`` names the offending sub-element ("Edge7", "Vertex3") or is None;
    the message starts with it so that it can be shown as is.
    """

    def __init__(self, message, element=None):
        if element and not message.startswith(element):
            message = "%s: %s" % (element, message)
        super().__init__(message)
        self.element = element


class RadiusTooLarge(RoundError):
    """The rolling ball does not fit; ``limit`` is the largest radius that does (mm)."""

    def __init__(self, element, radius, limit, reason="the adjacent faces allow"):
        if limit is None:
            text = "radius %.4g mm exceeds what %s" % (radius, reason)
        else:
            text = "radius %.4g mm exceeds what %s, about %.3g mm" % (radius, reason, limit)
        super().__init__(text, element)
        self.radius = radius
        self.limit = limit
