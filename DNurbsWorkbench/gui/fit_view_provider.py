# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the surface-fit feature: its icon, its points under it in the tree,
and its task panel."""

from .view_provider import ViewProviderDNurbs


class ViewProviderDNurbsFit(ViewProviderDNurbs):
    icon_file = "DNurbs_Fit.svg"

    def task_panel(self, obj):
        from .fit_panel import FitPanel

        self.panel = FitPanel(obj)  # kept for tests and scripts; never saved
        return self.panel

    def claimChildren(self):
        source = self.Object.Source
        return [source] if source is not None else []
