# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_SculptFeature: make a D-NURBS surface (or curve) feature from a selected
B-spline face or edge. (The interactive sculpting mode, issue 10, is DNurbs_Sculpt.)"""

from .feature_command import FeatureCommand, object_source, selected_sub_elements


class CommandDNurbsSculptFeature(FeatureCommand):
    icon_file = "DNurbs_SculptFeature.svg"
    menu_text = "D-NURBS surface"
    tooltip = ("Make a D-NURBS surface (or curve) from the selected B-spline face (or edge): "
               "its material, boundary and springs are properties, and every recompute "
               "relaxes it to equilibrium")
    maker = "makeSculpt"
    selection_hint = "Select one B-spline face or edge (of any object), then run the command."

    def maker_arguments(self, selection):
        picked = selected_sub_elements(selection)
        if len(picked) != 1:
            return None
        obj, sub_element = picked[0]
        return f"{object_source(obj)}, {sub_element!r}"
