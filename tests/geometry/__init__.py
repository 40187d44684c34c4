# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of DNurbsWorkbench.geometry (rounding and its independent seam checker).

Run with ``/usr/bin/python3 -m unittest discover -s tests/geometry -t .`` from the
checkout, or through the project's test runner (freecadcmd).
"""

import os
import sys

try:
    import FreeCAD  # noqa: F401
except ImportError:             # plain /usr/bin/python3: FreeCAD's modules are here
    sys.path.append("/usr/lib/freecad/lib")
    import FreeCAD  # noqa: F401

# FreeCAD puts its Mod folders first on sys.path; test this checkout's package
_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if "DNurbsWorkbench" not in sys.modules and sys.path[:1] != [_ROOT]:
    sys.path.insert(0, _ROOT)
