# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the free-form deformation feature: its icon and its task panel.

Like the rounding feature's, it lists the Base under the feature in the tree,
stops the panel's selection observer when editing ends and shows the base again
when the feature is deleted: that behaviour is inherited.
"""

from .round_view_provider import ViewProviderDNurbsRound


class ViewProviderDNurbsFFD(ViewProviderDNurbsRound):
    """Shows a DNurbsFFD with the FFD icon; its Base is listed as its child."""

    icon_file = "DNurbs_FFD.svg"

    def task_panel(self, obj):
        from .ffd_panel import FFDTaskPanel

        self.panel = FFDTaskPanel(obj)  # kept for tests and macros; not saved
        return self.panel
