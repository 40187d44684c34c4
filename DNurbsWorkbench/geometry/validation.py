# SPDX-License-Identifier: GPL-3.0-or-later
"""The last word before a rounded solid is returned: validity and every new seam.

The seams are measured by the independent checker (continuity.py) against the
limits of issue 5; a solid that misses them is refused, never returned.
"""

from .continuity import shape_seams
from .errors import RoundError

# limits the result must meet at every new seam (the checker's numbers)
SEAM_GAP = 1e-7          # mm
SEAM_ANGLE = 1e-4        # degrees
SEAM_R_DK = 1e-3         # radius * |curvature jump|, G2 only


def validate(solid, blends, radius, continuity, samples):
    """Measure every seam of the blend faces; raise unless all limits hold.

    Returns the worst numbers.  ``r_dk`` is measured where a blend meets a face;
    where two blend faces of a tangent chain meet, the blend can only be G1 (the
    chain's own faces jump in curvature along the chain there: a line running into
    an arc), so that jump is reported as ``r_dk_joints`` and not held to the G2 limit.
    """
    if not solid.isValid():
        raise RoundError("the rounded solid is not valid (the blends may overlap each other "
                         "or other faces)")
    if len(solid.Shells) != 1 or not solid.Shells[0].isClosed():
        raise RoundError("the rounded solid is not closed")
    worst = {"gap": 0.0, "angle": 0.0, "r_dk": 0.0, "r_dk_joints": 0.0}
    all_pieces = [p for b in blends for p in b.pieces]
    faces = solid.Faces
    for b in blends:
        pieces = [f for f in faces if any(f.isSame(p) for p in b.pieces)]
        for seam in shape_seams(solid, pieces, samples=samples, radius=radius):
            worst["gap"] = max(worst["gap"], seam["gap"])
            if not seam["smooth"]:
                continue
            worst["angle"] = max(worst["angle"], seam["angle"])
            joint = all(any(faces[i - 1].isSame(p) for p in all_pieces) for i in seam["faces"])
            key = "r_dk_joints" if joint else "r_dk"
            worst[key] = max(worst[key], seam["r_dk"])
    if worst["gap"] > SEAM_GAP or worst["angle"] > SEAM_ANGLE or (
            continuity == "G2" and worst["r_dk"] > SEAM_R_DK):
        raise RoundError("the blend misses its continuity limits (gap %.2g mm, angle %.2g deg, "
                         "r*dk %.2g)" % (worst["gap"], worst["angle"], worst["r_dk"]))
    return worst
