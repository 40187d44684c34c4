# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_Morph: blend the first selected closed profile into the last one (the ones in
between are intermediate shapes) with a constrained D-NURBS surface."""

from .feature_command import FeatureCommand, object_source


def selected_profiles(selection):
    """Python source of each selected profile, in selection order: an object, or
    (object, "Edge3") when one edge or face of it is picked; None for fewer than two."""
    picked = []
    for item in selection:
        subs = [n for n in item.SubElementNames if n.startswith(("Edge", "Face"))]
        if len(subs) > 1:
            return None
        source = object_source(item.Object)
        picked.append(f"({source}, {subs[0]!r})" if subs else source)
    return picked if len(picked) >= 2 else None


class CommandDNurbsMorph(FeatureCommand):
    icon_file = "DNurbs_Morph.svg"
    menu_text = "Morph"
    tooltip = ("Morph the first selected closed planar profile (sketch, wire, closed edge) "
               "into the last one through a D-NURBS surface whose sections are the "
               "intermediate shapes (paper section 7.6)")
    maker = "makeMorph"
    selection_hint = ("Select two or more closed planar profiles (sketches, wires or closed "
                      "edges), the first and the last in the order of the blend.")

    def maker_arguments(self, selection):
        picked = selected_profiles(selection)
        if picked is None:
            return None
        if any(p.startswith("(") for p in picked[1:-1]):
            return None  # intermediate shapes are whole objects
        middle = f", intermediate=[{', '.join(picked[1:-1])}]" if len(picked) > 2 else ""
        return f"{picked[0]}, {picked[-1]}{middle}"
