# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs_TrimmedPatch: trim a selected face with loops in its parameter plane (§7.2):
the face's own loops, or selected sketches drawn in (u, v)."""

from .feature_command import FeatureCommand, object_source, selected_sub_elements


def face_and_sketches(selection):
    """((object, "FaceN"), [sketch objects]) for one selected face plus any selected
    whole objects with wires (the loops), else None."""
    faces = selected_sub_elements([item for item in selection if item.SubElementNames],
                                  prefixes=("Face",))
    sketches = [item.Object for item in selection
                if not item.SubElementNames and getattr(item.Object, "Shape", None) is not None
                and item.Object.Shape.Wires and not item.Object.Shape.Faces]
    if len(faces) == 1:
        return faces[0], sketches
    whole = [item.Object for item in selection if not item.SubElementNames
             and getattr(item.Object, "Shape", None) is not None and len(item.Object.Shape.Faces) == 1]
    if not faces and len(whole) == 1:
        return (whole[0], "Face1"), sketches
    return None


class CommandDNurbsTrimmedPatch(FeatureCommand):
    icon_file = "DNurbs_TrimmedPatch.svg"
    menu_text = "Trimmed patch"
    tooltip = ("Make a trimmed D-NURBS patch from the selected face: its material is cut "
               "away outside trimming loops (the face's own, or selected sketches drawn in "
               "its parameter plane), and springs deform what is left")
    maker = "makeTrimmedPatch"
    selection_hint = ("Select one face, and optionally sketches with closed wires drawn in "
                      "the face's (u, v) plane (the largest wire is the outer loop), then run "
                      "the command.")

    def maker_arguments(self, selection):
        picked = face_and_sketches(selection)
        if picked is None:
            return None
        (obj, sub_element), sketches = picked
        loops = "[" + ", ".join(object_source(s) for s in sketches) + "]" if sketches else "None"
        return f"{object_source(obj)}, {loops}, {sub_element!r}"
