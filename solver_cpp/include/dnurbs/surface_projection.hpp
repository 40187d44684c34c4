// SPDX-License-Identifier: GPL-3.0-or-later
// The foot point of a point on an elementary surface, in closed form.
//
// The formulas are OpenCASCADE's (ElSLib::Parameters), which FreeCAD's
// Surface.parameter uses on planes, cylinders, cones, spheres and tori: the
// point is read in the surface's frame (x, y, z) and
//   plane     u = x, v = y
//   cylinder  u = atan2(y, x), v = z
//   cone      u = atan2(y, x) (turned by pi on the far side of the apex),
//             v = sin a (x cos u + y sin u - R) + cos a z
//   sphere    u = atan2(y, x), v = atan(z / sqrt(x^2 + y^2))
//   torus     u = atan2(y, x) (the nearer of u, u + pi when R < r),
//             v = the angle of the point about the meridian circle's centre
// with angles in [0, 2 pi).  This is the orthogonal projection wherever the
// nearest point is unique (everywhere near the surface, off its axis).
//
// Why a second foot point beside foot_point.hpp: the two follow two different
// Python references to round-off.  This one is the blend build's
// (geometry/blend_patch.py, boundary_errors: OrientedSurface.parameter, i.e.
// Surface.parameter on an elementary face) and is used by boundary_errors.hpp;
// it needs no start and no iteration, but exists only for elementary surfaces.
// foot_point.hpp is the continuity checker's Gauss-Newton from a start, on any
// face (B-spline faces too), used by seam_check.hpp; on an elementary face it
// reaches the same foot only to the iteration's tolerance.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"

namespace dnurbs {

// (u, v) of the foot point of x on s.
Eigen::Vector2d foot_parameters(const AnalyticSurface& s, const Eigen::Vector3d& x);

}  // namespace dnurbs
