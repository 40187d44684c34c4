# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the swing feature (as the sweep's, with the Swing icon and panel)."""

from .sweep_view_provider import ViewProviderDNurbsSweep


class ViewProviderDNurbsSwing(ViewProviderDNurbsSweep):
    icon_file = "DNurbs_Swing.svg"

    def task_panel(self, obj):
        from .swing_panel import SwingTaskPanel
        self.panel = SwingTaskPanel(obj)  # not saved
        return self.panel
