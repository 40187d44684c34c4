# SPDX-License-Identifier: GPL-3.0-or-later
"""Adding a feature's properties from one table, for new objects and for old files.

Every feature declares its properties as rows ``(type, name, group, tooltip,
default)`` and calls ``add_properties`` from ``__init__`` and from
``onDocumentRestored``: a file saved by an older version then gains the
properties added since, with their defaults, and keeps every value it holds.
A property whose declared type has changed since the file was saved (a bare
``App::PropertyFloat`` that became an ``App::PropertyLength``) is re-created with
the new type and its saved value.

``PropertyTable`` is the proxy mixin that wires this up: set ``properties`` (and
``enumerations``, ``read_only``, ``hidden``) on the class.
"""

EDITOR_NORMAL, EDITOR_READ_ONLY, EDITOR_HIDDEN = 0, 1, 2


def add_properties(obj, properties, enumerations=None, read_only=("Status",), hidden=()):
    """Add the rows of ``properties`` that ``obj`` lacks, then set the editor modes.

    Parameters
    ----------
    obj : App.DocumentObject (a Part::FeaturePython)
    properties : sequence of (type, name, group, tooltip, default)
        ``default`` None leaves FreeCAD's default; an enumeration's default is
        one of its choices; a constraint property's default is its
        (value, min, max, step) tuple.
    enumerations : dict, optional
        {name: [choices]} of the App::PropertyEnumeration rows.
    read_only, hidden : sequence of str
        Names shown read-only (results, Status) or not shown at all.

    Returns the names of the properties added (empty for an up-to-date object).
    """
    enumerations = enumerations or {}
    added = []
    for type_name, name, group, tooltip, default in properties:
        if name in obj.PropertiesList:
            if obj.getTypeIdOfProperty(name) == type_name:
                continue
            _retype(obj, type_name, name, group, tooltip)
            continue
        obj.addProperty(type_name, name, group, tooltip)
        if name in enumerations:
            setattr(obj, name, list(enumerations[name]))
        if default is not None:
            setattr(obj, name, default)
        added.append(name)
    for name in read_only:
        obj.setEditorMode(name, EDITOR_READ_ONLY)
    for name in hidden:
        obj.setEditorMode(name, EDITOR_HIDDEN)
    return added


def _retype(obj, type_name, name, group, tooltip):
    """Re-create ``name`` with ``type_name``, keeping the value it holds (a number
    saved as a bare float keeps its millimetres as a length)."""
    value = getattr(obj, name)
    obj.removeProperty(name)
    obj.addProperty(type_name, name, group, tooltip)
    setattr(obj, name, getattr(value, "Value", value))


class PropertyTable:
    """Proxy mixin: the properties of ``properties`` on new objects and old files.

    Subclasses set the class attributes; ``__init__`` installs the proxy and adds
    the properties, ``onDocumentRestored`` adds the ones an older file lacks.
    """

    properties = ()
    enumerations = {}
    read_only = ("Status",)
    hidden = ()

    def __init__(self, obj):
        obj.Proxy = self
        self.add_missing_properties(obj)

    def add_missing_properties(self, obj):
        """Add the properties this version knows and ``obj`` lacks (new objects, old files)."""
        return add_properties(obj, self.properties, self.enumerations, self.read_only,
                              self.hidden)

    def onDocumentRestored(self, obj):
        self.add_missing_properties(obj)
