# SPDX-License-Identifier: GPL-3.0-or-later
"""The last word before a rounded solid is returned: validity and every new seam.

The seams are measured against the limits of issue 5 with the independent
checker's definitions (continuity.py), by its compiled twin seam_check.py (the
same numbers to round-off; a seam the compiled path cannot measure goes to
continuity.py itself); a solid that misses them is refused, never returned.
"""

from .errors import RoundError
from .seam_check import ShapeSeams

# limits the result must meet at every new seam (the checker's numbers)
SEAM_GAP = 1e-7          # mm
SEAM_ANGLE = 1e-4        # degrees
SEAM_R_DK = 1e-3         # radius * |curvature jump|, G2 only


def validate(solid, blends, corners, radius, continuity, samples):
    """Measure every seam of the blend and corner faces; raise unless all limits hold.

    Returns the worst numbers.  ``r_dk`` is measured where a blend meets a face or
    a corner patch; where two blend faces of a tangent chain meet, the blend can
    only be G1 (the chain's own faces jump in curvature along the chain there: a
    line running into an arc), so that jump is reported as ``r_dk_joints`` and not
    held to the G2 limit.
    """
    if not solid.isValid():
        raise RoundError("the rounded solid is not valid (the blends may overlap each other "
                         "or other faces)")
    if len(solid.Shells) != 1 or not solid.Shells[0].isClosed():
        raise RoundError("the rounded solid is not closed")
    worst = {"gap": 0.0, "angle": 0.0, "r_dk": 0.0, "r_dk_joints": 0.0}
    shape = ShapeSeams(solid, samples, radius)
    groups = [b.pieces for b in blends] + [[c.face] for c in corners]
    for group in groups:
        members = {shape.index_of(p) for p in group} - {None}
        if len(members) != len(group):
            raise RoundError("a new face was lost while assembling the rounded solid")
        for seam in shape.seams(sorted(members)):
            worst["gap"] = max(worst["gap"], seam["gap"])
            if not seam["smooth"]:
                continue
            worst["angle"] = max(worst["angle"], seam["angle"])
            # a joint: both faces are pieces of this same chain's blend
            joint = all(i - 1 in members for i in seam["faces"])
            key = "r_dk_joints" if joint else "r_dk"
            worst[key] = max(worst[key], seam["r_dk"])
    if worst["gap"] > SEAM_GAP or worst["angle"] > SEAM_ANGLE or (
            continuity == "G2" and worst["r_dk"] > SEAM_R_DK):
        raise RoundError("the blend misses its continuity limits (gap %.2g mm, angle %.2g deg, "
                         "r*dk %.2g)" % (worst["gap"], worst["angle"], worst["r_dk"]))
    return worst
