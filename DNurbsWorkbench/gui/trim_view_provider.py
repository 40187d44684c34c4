# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the trimmed patch feature: its icon, its source face and loop
sketches under it in the tree, and its task panel."""

from .view_provider import ViewProviderDNurbs


class ViewProviderDNurbsTrimmedPatch(ViewProviderDNurbs):
    icon_file = "DNurbs_TrimmedPatch.svg"

    def task_panel(self, obj):
        from .trim_panel import TrimmedPatchPanel

        self.panel = TrimmedPatchPanel(obj)  # kept for tests and scripts; never saved
        return self.panel

    def claimChildren(self):
        source = self.Object.Source
        return ([source[0]] if source else []) + list(self.Object.Loops)

    def onDelete(self, vobj, subelements):
        for child in self.claimChildren():
            if getattr(child, "ViewObject", None) is not None:
                child.ViewObject.Visibility = True
        return True
