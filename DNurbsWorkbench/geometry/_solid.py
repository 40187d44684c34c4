# SPDX-License-Identifier: GPL-3.0-or-later
"""Close a swept or swung B-spline face into a solid with planar caps.

The face's free boundary (its edges that are neither seams nor degenerated)
splits into closed loops; each loop must be planar and gets a planar cap built
on the very same edges, so that the shell is connected. Where a generator is
periodic the surface closes on itself and needs no cap; where a swung profile
ends on the axis the boundary is a point (a degenerated edge), no cap either.
"""

import FreeCAD  # noqa: F401  (Part needs FreeCAD first)
import Part

from ._cross_section_errors import CrossSectionError

TOLERANCE = 1e-7  # mm: OpenCASCADE's Precision::Confusion


def free_boundary(face):
    """Edges of ``face`` that bound it (not seams, not degenerated)."""
    return [e for e in face.Edges if not e.Degenerated and not e.isSeam(face)]


def closed_solid(face, what, tolerance=TOLERANCE):
    """A valid solid bounded by ``face`` and planar caps on its boundary loops.

    ``what`` names the surface in messages ("the sweep"). Raises
    CrossSectionError when a loop is open or not planar, or OpenCASCADE
    finds the result invalid."""
    caps = [_cap(loop, what, tolerance) for loop in Part.sortEdges(free_boundary(face))]
    shell = Part.Shell([face] + caps)
    shell.fix(tolerance, tolerance, tolerance)  # makes the faces' orientations agree
    if not shell.isClosed():
        raise CrossSectionError("%s does not close into a solid (its boundary has free edges)" % what)
    solid = Part.Solid(shell)
    if solid.Volume < 0:
        solid.reverse()
    if not solid.isValid():
        raise CrossSectionError("%s gives an invalid solid (OpenCASCADE's check fails); the surface "
                                "may cut itself" % what)
    return solid


def _cap(loop, what, tolerance):
    wire = Part.Wire(loop)
    if not wire.isClosed():
        raise CrossSectionError("%s has an open boundary, so it cannot be capped into a solid" % what)
    size = max(wire.BoundBox.DiagonalLength, 1.0)
    if wire.findPlane(tolerance * size) is None:
        raise CrossSectionError("%s has a boundary that is not planar (near %s), so it cannot be "
                                "capped into a solid" % (what, _where(wire)))
    cap = Part.Face(wire)
    if not cap.isValid():
        raise CrossSectionError("%s: the cap on its boundary near %s is invalid" % (what, _where(wire)))
    return cap


def _where(wire):
    c = wire.BoundBox.Center
    return "(%.4g, %.4g, %.4g)" % (c.x, c.y, c.z)
