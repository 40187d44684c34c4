# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the D-NURBS surface feature: its icon, its source under it in the
tree, and its task panel."""

from .view_provider import ViewProviderDNurbs


class ViewProviderDNurbsSculpt(ViewProviderDNurbs):
    icon_file = "DNurbs_SculptFeature.svg"

    def task_panel(self, obj):
        from .sculpt_panel import SculptPanel

        self.panel = SculptPanel(obj)  # kept for tests and scripts; never saved
        return self.panel

    def claimChildren(self):
        source = self.Object.Source
        return [source[0]] if source else []
