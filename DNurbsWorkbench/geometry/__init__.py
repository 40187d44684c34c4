# SPDX-License-Identifier: GPL-3.0-or-later
"""Part shapes in, Part shapes out, no document: rounding and friends."""

from .continuity import seam_continuity, shape_seams
from .errors import RadiusTooLarge, RoundError
from .round_edges import round_edges

__all__ = ["round_edges", "seam_continuity", "shape_seams", "RoundError", "RadiusTooLarge"]
