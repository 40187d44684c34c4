# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Sweep: sweep the first selected curve (profile) along the second (trajectory)."""

from .feature_command import FeatureCommand, object_source


def generator_selection(selection):
    """Python source of the (profile, trajectory) arguments: two selected objects, each
    whole or with some of its edges, first the profile; None when it does not fit."""
    if len(selection) != 2:
        return None
    arguments = []
    for item in selection:
        names = list(item.SubElementNames)
        if any(not n.startswith("Edge") for n in names):
            return None
        shape = getattr(item.Object, "Shape", None)
        if shape is None or shape.isNull() or not shape.Edges:
            return None
        source = object_source(item.Object)
        arguments.append(f"({source}, {names!r})" if names else source)
    return ", ".join(arguments)


class CommandDNurbsSweep(FeatureCommand):
    icon_file = "DNurbs_Sweep.svg"
    menu_text = "Sweep"
    tooltip = ("Sweep a D-NURBS profile along a D-NURBS trajectory (a generalized cylinder): "
               "select the profile, then the trajectory (objects or their edges); springs on the "
               "surface or the curves reshape both generators")
    maker = "makeSweep"
    selection_hint = ("Select the profile, then the trajectory: two objects (or edges of two "
                      "objects), then run the command.")

    def maker_arguments(self, selection):
        return generator_selection(selection)
