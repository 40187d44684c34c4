# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Sculpt: enter the interactive sculpt mode on a D-NURBS surface feature
(sculpt_mode.py). The feature itself is made by DNurbs_SculptFeature."""

import FreeCAD
import FreeCADGui

from .. import paths
from .feature_command import solver_problem
from .messages import show_error

MENU_TEXT = "Sculpt"
SELECTION_HINT = ("Select one D-NURBS surface (made with D-NURBS surface), then run Sculpt "
                  "to pull it around with the mouse.")


def selected_sculpt_feature(selection):
    """The one DNurbsSculpt feature in ``selection`` (SelectionObjects), else None."""
    found = {item.Object.Name: item.Object for item in selection
             if type(getattr(item.Object, "Proxy", None)).__name__ == "DNurbsSculpt"}
    if len(found) != 1 or len(selection) != 1:
        return None
    return next(iter(found.values()))


class CommandDNurbsSculpt:
    """Opens the sculpt task panel on the selected D-NURBS surface."""

    def GetResources(self):
        return {"Pixmap": paths.icon_path("DNurbs_Sculpt.svg"), "MenuText": MENU_TEXT,
                "ToolTip": ("Sculpt the selected D-NURBS surface interactively: drag it with "
                            "the mouse, springs pull it live; OK keeps the pinned springs "
                            "and the material as the feature's properties")}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        obj = selected_sculpt_feature(FreeCADGui.Selection.getSelectionEx())
        if obj is None:
            show_error(MENU_TEXT, SELECTION_HINT)
            return
        problem = solver_problem()
        if problem:
            show_error(MENU_TEXT, problem)
            return
        if FreeCADGui.Control.activeDialog():
            show_error(MENU_TEXT, "Close the open task panel first.")
            return
        if "Touched" in obj.State or "Invalid" in obj.State:
            obj.Document.recompute()
        from .sculpt_mode import SculptMode

        try:
            mode = SculptMode(obj)
        except ValueError as error:  # the feature cannot be sculpted: say why
            show_error(MENU_TEXT, str(error))
            return
        FreeCADGui.Selection.clearSelection()
        mode.show()
