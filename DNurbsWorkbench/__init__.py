# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs: Dynamic NURBS for FreeCAD (provisional package header; see foundation)."""
from . import solver  # noqa: F401  (the facade imports the compiled core lazily)
