# SPDX-License-Identifier: GPL-3.0-or-later
"""Test support: FreeCAD on sys.path and the convert module of this checkout.

The package of this checkout comes first on sys.path, so the tests exercise
these files even when another DNurbsWorkbench (an installed copy) exists.
It is imported under its real name: a second copy of the compiled module
under another name would clash with the first (pybind11 registers its types
once per process).
"""

import importlib
import importlib.machinery
import importlib.util
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_FREECAD_LIBS = ("/usr/lib/freecad/lib", "/usr/lib/freecad-python3/lib")


def _import_freecad():
    try:
        import FreeCAD  # noqa: F401  (inside freecadcmd it is already there)
    except ImportError:
        sys.path.extend(p for p in _FREECAD_LIBS if os.path.isdir(p))
        import FreeCAD  # noqa: F401
    import Part  # noqa: F401  (must follow FreeCAD, or Part segfaults)


def _load_convert():
    if ROOT not in sys.path:
        sys.path.insert(0, ROOT)
    return importlib.import_module("DNurbsWorkbench.convert")


_import_freecad()
convert = _load_convert()
