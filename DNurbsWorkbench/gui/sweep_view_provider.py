# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the sweep feature: its icon, its generators under it in the tree,
its task panel."""

from .view_provider import ViewProviderDNurbs


class ViewProviderDNurbsSweep(ViewProviderDNurbs):
    """Shows a DNurbsSweep with the Sweep icon; the linked generators are its children."""

    icon_file = "DNurbs_Sweep.svg"
    panel_class_name = "SweepTaskPanel"

    def claimChildren(self):
        children = []
        for role in ("Profile", "Trajectory"):
            for source, _ in getattr(self.Object, role, None) or []:
                if source not in children:
                    children.append(source)
        return children

    def task_panel(self, obj):
        from . import sweep_panel
        self.panel = getattr(sweep_panel, self.panel_class_name)(obj)  # not saved
        return self.panel

    def onDelete(self, vobj, subelements):
        for source in self.claimChildren():
            if getattr(source, "ViewObject", None) is not None:
                source.ViewObject.Visibility = True
        return True
