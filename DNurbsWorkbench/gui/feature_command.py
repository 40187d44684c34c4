# SPDX-License-Identifier: GPL-3.0-or-later
"""Base of the commands that create one feature through its make* function.

``Activated`` runs ``DNurbsWorkbench.<maker>(<arguments>)`` with
``FreeCADGui.doCommand`` (so the Python console and macros record it) inside a
document transaction, then opens the new feature's task panel in the same
transaction: the panel's OK commits it (one undo step), Cancel aborts it, which
also removes the new feature. Nothing is created when the selection does not
fit or the solver is not built: the user gets one message box instead.
"""

import FreeCAD
import FreeCADGui

from .. import paths
from .messages import show_error


class FeatureCommand:
    """Subclass, set the class attributes, implement ``maker_arguments``."""

    icon_file = ""       # in resources/icons/
    menu_text = ""
    tooltip = ""
    maker = ""           # a make* function exported by DNurbsWorkbench, e.g. "makeSculpt"
    selection_hint = ""  # what to select, shown when the selection does not fit
    needs_solver = True

    def GetResources(self):
        return {"Pixmap": paths.icon_path(self.icon_file), "MenuText": self.menu_text,
                "ToolTip": self.tooltip}

    def maker_arguments(self, selection):
        """Python source of the make* call's arguments for ``selection`` (a list of
        SelectionObject, as Gui.Selection.getSelectionEx() returns), or None when
        the selection does not fit. Called often (IsActive): keep it cheap."""
        raise NotImplementedError

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        arguments = self.maker_arguments(FreeCADGui.Selection.getSelectionEx())
        if arguments is None:
            show_error(self.menu_text, self.selection_hint)
            return
        if self.needs_solver:
            problem = solver_problem()
            if problem:
                show_error(self.menu_text, problem)
                return
        doc = FreeCAD.ActiveDocument
        doc.openTransaction(self.menu_text)
        try:
            FreeCADGui.addModule("DNurbsWorkbench")
            FreeCADGui.doCommand(f"obj = DNurbsWorkbench.{self.maker}({arguments})")
        except ValueError as error:  # the make* function refused its input
            doc.abortTransaction()
            show_error(self.menu_text, str(error))
            return
        FreeCADGui.doCommand("Gui.ActiveDocument.setEdit(obj.Name, 0)")
        if not FreeCADGui.Control.activeDialog():  # no task panel: nothing left to confirm
            doc.commitTransaction()


def solver_problem():
    """Why the solver cannot be used ("DNurbs solver not built: run make"), or None."""
    from .. import solver
    from ..features._solver import require_solver

    try:
        require_solver()
    except solver.SolverNotBuilt as error:
        return str(error)
    return None


def selected_sub_elements(selection, prefixes=("Face", "Edge")):
    """[(object, sub-element name)] of the selected faces/edges, in selection order;
    a selected object with a single face (or edge) counts as that element."""
    picked = []
    for item in selection:
        names = [n for n in item.SubElementNames if n.startswith(prefixes)]
        if names:
            picked.extend((item.Object, name) for name in names)
        elif not item.SubElementNames:
            shape = getattr(item.Object, "Shape", None)
            if shape is not None and len(shape.Faces) == 1 and "Face" in prefixes:
                picked.append((item.Object, "Face1"))
            elif shape is not None and not shape.Faces and len(shape.Edges) == 1:
                picked.append((item.Object, "Edge1"))
    return picked


def object_source(obj):
    """Python source that finds ``obj`` again in a macro: App.getDocument(..).getObject(..)."""
    return f"App.getDocument({obj.Document.Name!r}).getObject({obj.Name!r})"
