# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Round: round the selected edges of a solid with curvature-continuous blends."""

from .feature_command import FeatureCommand, object_source

DEFAULT_RADIUS = 1.0     # mm; the task panel sets the real one


def selected_edges(selection):
    """(object, [edge names]) when the selection is edges of one object, else None."""
    picked = [(item.Object, [n for n in item.SubElementNames if n.startswith("Edge")])
              for item in selection]
    picked = [(obj, names) for obj, names in picked if names]
    if len(picked) != 1 or len(selection) != 1:
        return None
    return picked[0]


class CommandDNurbsRound(FeatureCommand):
    icon_file = "DNurbs_Round.svg"
    menu_text = "Round"
    tooltip = ("Round the selected edges of a solid with D-NURBS blends that are curvature "
               "continuous (G2) with the faces; the contact curves are those of Part Fillet's "
               "rolling ball of the same radius")
    maker = "makeRound"
    selection_hint = "Select one or more edges of one solid, then run the command."

    def maker_arguments(self, selection):
        picked = selected_edges(selection)
        if picked is None:
            return None
        obj, names = picked
        return f"{object_source(obj)}, {names!r}, {DEFAULT_RADIUS!r}"
