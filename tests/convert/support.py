# SPDX-License-Identifier: GPL-3.0-or-later
"""Test support: FreeCAD on sys.path and the convert module of this checkout.

The package is loaded from this checkout under a private alias, so the tests
exercise these files even when another DNurbsWorkbench (an installed copy)
is importable, and do not depend on the package's __init__.py.
"""

import importlib
import importlib.machinery
import importlib.util
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_FREECAD_LIBS = ("/usr/lib/freecad/lib", "/usr/lib/freecad-python3/lib")
_ALIAS = "_dnurbs_convert_under_test"


def _import_freecad():
    try:
        import FreeCAD  # noqa: F401  (inside freecadcmd it is already there)
    except ImportError:
        sys.path.extend(p for p in _FREECAD_LIBS if os.path.isdir(p))
        import FreeCAD  # noqa: F401
    import Part  # noqa: F401  (must follow FreeCAD, or Part segfaults)


def _load_convert():
    if _ALIAS not in sys.modules:
        spec = importlib.machinery.ModuleSpec(_ALIAS, None, is_package=True)
        spec.submodule_search_locations = [os.path.join(ROOT, "DNurbsWorkbench")]
        sys.modules[_ALIAS] = importlib.util.module_from_spec(spec)
    return importlib.import_module(_ALIAS + ".convert")


_import_freecad()
convert = _load_convert()
