# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the rounding feature: its icon, the base under it in the tree."""

from .view_provider import ViewProviderDNurbs


class ViewProviderDNurbsRound(ViewProviderDNurbs):
    """Shows a DNurbsRound with the Round icon; its Base is listed as its child."""

    icon_file = "DNurbs_Round.svg"

    def claimChildren(self):
        base = getattr(self.Object, "Base", None)
        return [base] if base is not None else []

    def task_panel(self, obj):
        from .round_panel import RoundTaskPanel
        self.panel = RoundTaskPanel(obj)     # kept for tests and macros; not saved
        return self.panel

    def unsetEdit(self, vobj, mode=0):
        panel = getattr(self, "panel", None)
        if panel is not None:
            panel.cleanup()
        return super().unsetEdit(vobj, mode)

    def onDelete(self, vobj, subelements):
        base = getattr(vobj.Object, "Base", None)
        if base is not None and getattr(base, "ViewObject", None) is not None:
            base.ViewObject.Visibility = True
        return True
