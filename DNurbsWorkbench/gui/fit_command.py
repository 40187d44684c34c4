# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Fit: fit a D-NURBS surface to the selected points (a Points cloud, a Mesh or
a shape's vertices), paper §7.4."""

from .feature_command import FeatureCommand, object_source


class CommandDNurbsFit(FeatureCommand):
    icon_file = "DNurbs_Fit.svg"
    menu_text = "Fit surface to points"
    tooltip = ("Fit a D-NURBS surface to the selected points (Points cloud, Mesh or a shape's "
               "vertices): springs to the nearest material points, or interpolation; the spring "
               "constant may be chosen by cross-validation")
    maker = "makeFit"
    selection_hint = "Select one object holding points: a Points cloud, a Mesh, or a shape with vertices."

    def maker_arguments(self, selection):
        objects = [item.Object for item in selection]
        if len(objects) != 1 or not has_points(objects[0]):
            return None
        return object_source(objects[0])


def has_points(obj):
    """True when obj holds a point cloud, a mesh or a shape with at least 3 vertices."""
    for prop in ("Points", "Mesh"):
        kernel = getattr(obj, prop, None)
        if kernel is not None and hasattr(kernel, "Points"):
            return True
    shape = getattr(obj, "Shape", None)
    return shape is not None and not shape.isNull() and len(shape.Vertexes) >= 3
