# SPDX-License-Identifier: GPL-3.0-or-later
"""Base of the workbench's view providers: the icon, and editing in a task panel."""

import FreeCADGui

from .. import paths
from ..features._state import StateMixin

EDIT_MODE_DEFAULT = 0  # FreeCAD's "Default" edit mode; others (Transform, ...) stay FreeCAD's


class ViewProviderDNurbs(StateMixin):
    """Shows a feature with its icon; double-click (or Edit) opens ``task_panel(obj)``.

    Subclasses set ``icon_file`` and override ``task_panel``. Nothing but the
    declared ``persistent_attributes`` is saved (``self.Object`` is not JSON).
    """

    icon_file = "DNurbsWorkbench.svg"

    def __init__(self, vobj):
        vobj.Proxy = self
        self.attach(vobj)

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object

    def getIcon(self):
        return paths.icon_path(self.icon_file)

    def task_panel(self, obj):
        """The task panel editing ``obj``, or None when the feature has none."""
        return None

    def setEdit(self, vobj, mode=EDIT_MODE_DEFAULT):
        if mode != EDIT_MODE_DEFAULT:
            return None  # not handled here: FreeCAD's own edit modes
        panel = self.task_panel(vobj.Object)
        if panel is None:
            return False
        FreeCADGui.Control.showDialog(panel)
        return True

    def unsetEdit(self, vobj, mode=EDIT_MODE_DEFAULT):
        if mode != EDIT_MODE_DEFAULT:
            return None
        FreeCADGui.Control.closeDialog()
        return True

    def doubleClicked(self, vobj):
        FreeCADGui.ActiveDocument.setEdit(vobj.Object.Name, EDIT_MODE_DEFAULT)
        return True
