# SPDX-License-Identifier: GPL-3.0-or-later
"""Part shapes in, Part shapes out, no document: rounding and friends.

FreeCAD is imported before anything else: from plain /usr/bin/python3 (FreeCAD's lib
folder on sys.path), importing Part before FreeCAD segfaults, and several modules
of this package import Part first. Every ``import DNurbsWorkbench.geometry.<module>``
runs this file first, so they are all safe (tests/test_package.py checks it).
"""

import FreeCAD  # noqa: F401  (first: see above)

from .continuity import seam_continuity, shape_seams
from .errors import RadiusTooLarge, RoundError
from .round_edges import round_edges

__all__ = ["round_edges", "seam_continuity", "shape_seams", "RoundError", "RadiusTooLarge"]
