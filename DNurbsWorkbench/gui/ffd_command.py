# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_FFD: deform the selected object with a physics-based free-form deformation."""

from .feature_command import FeatureCommand, object_source


def selected_object(selection):
    """The one selected object that has a shape, else None."""
    objects = [item.Object for item in selection if hasattr(item.Object, "Shape")]
    return objects[0] if len(objects) == 1 and len(selection) == 1 else None


class CommandDNurbsFFD(FeatureCommand):
    icon_file = "DNurbs_FFD.svg"
    menu_text = "Free-form deformation"
    tooltip = ("Embed the selected object in a D-NURBS volume and deform it with springs and "
               "held lattice faces: the volume relaxes to equilibrium and the shape follows")
    maker = "makeFFD"
    selection_hint = "Select one object with a shape (a solid, shell or faces), then run the command."

    def maker_arguments(self, selection):
        obj = selected_object(selection)
        return None if obj is None else object_source(obj)
