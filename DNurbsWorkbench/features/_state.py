# SPDX-License-Identifier: GPL-3.0-or-later
"""Saving and restoring FeaturePython proxies and view providers.

FreeCAD stores ``obj.Proxy`` (and ``vobj.Proxy``) in the document as JSON:
0.20.2 asks ``__getstate__``/``__setstate__``, 0.21.2 and later ``dumps``/``loads``,
so every proxy defines all four, here once. Two traps this avoids:

* Python 3.11 gives every object a default ``__getstate__``; for a proxy without
  instance attributes it returns None, saved as ``null``, and reopening prints
  "setAttr failed". The state here is always a non-empty dict.
* A view provider that keeps ``self.Object``/``self.ViewObject`` cannot be
  saved ("Object of type FeaturePython is not JSON serializable"). Only the
  attributes named in ``persistent_attributes`` are saved; they must be plain
  JSON values (str, int, float, bool, None, lists and dicts of them).

On reopen FreeCAD creates the proxy without calling ``__init__`` and then calls
``__setstate__``/``loads``: class attributes are the defaults of anything a file
does not hold. Keep proxy classes importable under their saved module path
(``DNurbsWorkbench.features.sculpt.DNurbsSculpt``); leave an alias when renaming.
"""


class StateMixin:
    """JSON state for proxies and view providers: the class name, a version, and the
    instance attributes listed in ``persistent_attributes``."""

    #: Names of instance attributes saved with the document (JSON values only).
    persistent_attributes = ()
    #: Bump when the saved state changes meaning; migrate in ``restore_state``.
    state_version = 1

    def __getstate__(self):
        state = {"class": type(self).__name__, "state_version": self.state_version}
        for name in self.persistent_attributes:
            if name in self.__dict__:
                state[name] = self.__dict__[name]
        return state

    def __setstate__(self, state):
        # Files written by other tools or older versions may hold null or a bare value.
        if not isinstance(state, dict):
            state = {}
        self.restore_state(state)

    def restore_state(self, state):
        """Set the saved attributes; override to migrate older ``state_version``s."""
        for name in self.persistent_attributes:
            if name in state:
                setattr(self, name, state[name])

    # FreeCAD 0.21.2+ names for the same two operations.
    def dumps(self):
        return self.__getstate__()

    def loads(self, state):
        self.__setstate__(state)
