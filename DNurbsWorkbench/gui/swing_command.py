# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Swing: swing the first selected curve (profile, XZ plane) around the second
(trajectory, XY plane)."""

from .feature_command import FeatureCommand
from .sweep_command import generator_selection


class CommandDNurbsSwing(FeatureCommand):
    icon_file = "DNurbs_Swing.svg"
    menu_text = "Swing"
    tooltip = ("Piegl's swung surface of a D-NURBS profile (XZ plane) and trajectory (XY plane): "
               "select the profile, then the trajectory; springs on the surface or the curves "
               "reshape both generators")
    maker = "makeSwing"
    selection_hint = ("Select the profile (in the XZ plane), then the trajectory (in the XY "
                      "plane): two objects or edges of two objects, then run the command.")

    def maker_arguments(self, selection):
        return generator_selection(selection)
