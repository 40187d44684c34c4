# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of DNurbsWorkbench/convert.py (Part <-> NURBS arrays).

Importing the package puts FreeCAD on sys.path and loads the convert module
of this checkout (see support.py), so test modules may import FreeCAD and
Part at the top.
"""

from . import support  # noqa: F401
