# SPDX-License-Identifier: GPL-3.0-or-later
"""View provider of the morph feature: its icon, its profiles under it in the tree, its
task panel."""

from .view_provider import ViewProviderDNurbs


def morph_inputs(obj):
    """The linked profile objects of a morph: ShapeA, the intermediates, ShapeB."""
    inputs = [obj.ShapeA[0]] if obj.ShapeA else []
    inputs += list(obj.Intermediate)
    inputs += [obj.ShapeB[0]] if obj.ShapeB else []
    return inputs


class ViewProviderDNurbsMorph(ViewProviderDNurbs):
    icon_file = "DNurbs_Morph.svg"

    def task_panel(self, obj):
        from .morph_panel import MorphPanel

        self.panel = MorphPanel(obj)  # kept for tests and scripts; never saved
        return self.panel

    def claimChildren(self):
        return morph_inputs(self.Object)

    def onDelete(self, vobj, subelements):
        for source in morph_inputs(vobj.Object):
            if getattr(source, "ViewObject", None) is not None:
                source.ViewObject.Visibility = True
        return True
