# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs: Dynamic NURBS (Terzopoulos and Qin, ACM TOG 13(2), 1994) for FreeCAD.

``import DNurbsWorkbench as dn`` is cheap: it imports neither FreeCAD's GUI nor the
compiled solver ``_dnurbs``. The public names are loaded on first use, so the
package imports, and the workbench loads, even when the solver has not been built;
only using it then fails, with "DNurbs solver not built: run make".

To export a public name, add one entry to ``_EXPORTS``:
``name: (module relative to this package, attribute or None for the module itself)``.
"""

import importlib

__version__ = "0.1.0"

_EXPORTS = {
    # the solver facade over the compiled core (shared/API.md §1)
    "solver": (".solver", None),
    # geometry level: Part shapes in, Part shapes out (shared/API.md §2)
    "fit_surface": (".geometry.fit", "fit_surface"),
    "round_edges": (".geometry.round_edges", "round_edges"),
    "sweep": (".geometry.sweep", "sweep"),
    "swing": (".geometry.swing", "swing"),
    "morph": (".geometry.morph", "morph"),
    "trimmed_patch": (".geometry.trim", "trimmed_patch"),
    # document level: parametric features (shared/API.md §3)
    "makeSculpt": (".features.sculpt", "makeSculpt"),
    "makeRound": (".features.round", "makeRound"),
    "makeSweep": (".features.sweep", "makeSweep"),
    "makeSwing": (".features.swing", "makeSwing"),
    "makeFit": (".features.fit", "makeFit"),
    "makeMorph": (".features.morph", "makeMorph"),
    "makeTrimmedPatch": (".features.trimmed_patch", "makeTrimmedPatch"),
    "ffd": (".geometry.ffd", "ffd"),
    "makeFFD": (".features.ffd", "makeFFD"),
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    """Import the module behind a public name on first access (PEP 562)."""
    try:
        module_name, attribute = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    module = importlib.import_module(module_name, __name__)
    value = module if attribute is None else getattr(module, attribute)
    globals()[name] = value  # later accesses are plain lookups
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
