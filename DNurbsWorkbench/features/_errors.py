# SPDX-License-Identifier: GPL-3.0-or-later
"""Input errors raised from execute(), reported by FreeCAD as one clear line.

A feature whose inputs are unusable raises from ``execute()``: FreeCAD then marks
it Invalid, keeps its last good Shape, does not recompute what depends on it and
shows the message (``obj.getStatusString()``). FreeCAD 0.20 also prints the
Python traceback of every such error, which buries the message a designer needs
and is indistinguishable in a log from a real bug. So::

    def execute(self, obj):
        with feature_errors(obj):
            ...                      # raise ValueError("Sculpt: mass must be > 0 kg")

lets *expected* errors (``ValueError`` and its subclasses, ``FeatureFailure``,
and a solver that is not built) reach FreeCAD without their traceback, while any
other exception (a bug) keeps its full traceback, which makes CI fail.

How: FreeCAD formats the error text right after execute() returns, through
CPython's traceback printer, which prints nothing when ``sys.tracebacklimit`` is 0.
The limit is set only while FreeCAD is recomputing the object ("Recompute" in
``obj.State``), and restored by a document observer as soon as FreeCAD signals
that the object or the document has been recomputed (FreeCAD sends one of the two
in every case, also after a failure). A direct Python call of execute() raises
normally, traceback and all.
"""

import contextlib
import sys

_UNSET = object()


class FeatureFailure(RuntimeError):
    """Valid inputs, but the feature could not be built (e.g. no equilibrium reached)."""


_saved_limits = []  # at most one entry: the sys.tracebacklimit to restore
_observer = None


def expected_error_types():
    """Exception types that describe bad input rather than a bug."""
    return (ValueError, FeatureFailure) + _solver_not_built_types()


def _solver_not_built_types():
    # The facade defines SolverNotBuilt (an ImportError) whether or not the
    # compiled module is there; before the facade exists, there is none.
    try:
        from ..solver import SolverNotBuilt
    except ImportError:
        return ()
    return (SolverNotBuilt,)


@contextlib.contextmanager
def feature_errors(obj, status_property=None):
    """Inside execute(obj): report expected errors as one line, without traceback.

    With ``status_property`` (e.g. "Status"), that string property of ``obj`` also
    receives the message, so the property editor shows why the feature failed.
    """
    _restore_limit()
    try:
        yield
    except expected_error_types() as error:
        if status_property:
            setattr(obj, status_property, f"failed: {error}")
        if "Recompute" in obj.State:
            _silence_traceback_until_recomputed()
        raise


def _silence_traceback_until_recomputed():
    _install_observer()
    if not _saved_limits:
        _saved_limits.append(getattr(sys, "tracebacklimit", _UNSET))
    sys.tracebacklimit = 0


def _restore_limit():
    if not _saved_limits:
        return
    previous = _saved_limits.pop()
    if previous is _UNSET:
        if hasattr(sys, "tracebacklimit"):
            del sys.tracebacklimit
    else:
        sys.tracebacklimit = previous


class _RestoreAfterRecompute:
    """Document observer: ends the silence once FreeCAD has reported the error."""

    def slotRecomputedObject(self, obj):
        _restore_limit()

    def slotRecomputedDocument(self, doc):
        _restore_limit()


def _install_observer():
    global _observer
    if _observer is None:
        import FreeCAD

        _observer = _RestoreAfterRecompute()
        FreeCAD.addDocumentObserver(_observer)
