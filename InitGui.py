# SPDX-License-Identifier: GPL-3.0-or-later
# DNurbs start-up, GUI level: registers the workbench.
# FreeCAD exec()s this file inside its own start-up code: there is no __file__, and
# names defined at top level are not visible from methods later, so every method
# imports what it needs. The class is not called DNurbsWorkbench: that name would
# shadow the package in the namespace this file runs in.

import FreeCADGui


class DNurbsWB(FreeCADGui.Workbench):
    """Dynamic NURBS: physics-based curves and surfaces as parametric Part features."""

    MenuText = "DNurbs"
    ToolTip = ("Dynamic NURBS (Terzopoulos and Qin 1994): curves and surfaces shaped by "
               "forces, springs and constraints, relaxed to equilibrium")
    Icon = __import__("DNurbsWorkbench.paths", fromlist=["icon_path"]).icon_path(
        "DNurbsWorkbench.svg")

    def Initialize(self):
        """Register the commands (first activation only; heavy imports happen here)."""
        from DNurbsWorkbench.gui import commands

        command_ids = commands.register_all()
        self.appendToolbar("DNurbs", command_ids)
        self.appendMenu("DNurbs", command_ids)

    def ContextMenu(self, recipient):
        from DNurbsWorkbench.gui import commands

        if recipient == "View":
            self.appendContextMenu("DNurbs", commands.command_ids())

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


FreeCADGui.addWorkbench(DNurbsWB())
