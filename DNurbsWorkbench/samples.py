# SPDX-License-Identifier: GPL-3.0-or-later
"""Sample parts shipped in resources/samples/, and how they were built.

The files are the reference (the demo, the tests and users load them); the
``build_*`` functions document and regenerate them (``write_samples()``), and a
test checks that the two agree. Every pole, weight and knot is a short decimal,
so the geometry survives FreeCAD's text BRep exactly (it keeps 15 digits).
"""

import os

from . import paths

#: file name -> builder, see the functions below
SAMPLES = {
    "wavy_patch.brep": "build_wavy_patch",
    "arc_curve.brep": "build_arc_curve",
}


def build_wavy_patch():
    """A bicubic, non-rational B-spline face of 6 x 6 poles over 100 mm x 80 mm, gently
    waved in z; parameter domain [0, 3] x [0, 3] (integer knots)."""
    import FreeCAD
    import Part

    heights = [[0.0, 2.0, 4.0, 4.0, 2.0, 0.0],
               [2.0, 8.0, 6.0, 2.0, 4.0, 2.0],
               [4.0, 6.0, -2.0, -4.0, 6.0, 4.0],
               [4.0, 2.0, -4.0, -6.0, 2.0, 4.0],
               [2.0, 4.0, 6.0, 2.0, 8.0, 2.0],
               [0.0, 2.0, 4.0, 4.0, 2.0, 0.0]]
    poles = [[FreeCAD.Vector(20.0 * i, 16.0 * j, heights[i][j]) for j in range(6)]
             for i in range(6)]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, [4, 1, 1, 4], [4, 1, 1, 4],
                                     [0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 2.0, 3.0],
                                     False, False, 3, 3)
    return Part.Face(surface)


def build_arc_curve():
    """A cubic, non-rational B-spline edge of 7 poles arching 60 mm over 120 mm in the
    xz plane; parameter domain [0, 4] (integer knots)."""
    import FreeCAD
    import Part

    poles = [FreeCAD.Vector(x, 0.0, z) for x, z in
             ((0.0, 0.0), (15.0, 30.0), (35.0, 55.0), (60.0, 60.0), (85.0, 55.0),
              (105.0, 30.0), (120.0, 0.0))]
    curve = Part.BSplineCurve()
    curve.buildFromPolesMultsKnots(poles, [4, 1, 1, 1, 4], [0.0, 1.0, 2.0, 3.0, 4.0], False, 3)
    return Part.Edge(curve)


def sample_shape(file_name):
    """The sample part ``resources/samples/<file_name>`` as a Part.Shape."""
    import Part

    path = paths.sample_path(file_name)
    if not os.path.isfile(path):
        raise ValueError(f"no sample part {file_name!r} in {paths.SAMPLES_DIR} "
                         f"(known: {', '.join(sorted(SAMPLES))})")
    shape = Part.Shape()
    shape.read(path)
    return shape


def write_samples():
    """Regenerate every sample file from its builder."""
    os.makedirs(paths.SAMPLES_DIR, exist_ok=True)
    for file_name, builder in SAMPLES.items():
        globals()[builder]().exportBrep(paths.sample_path(file_name))
