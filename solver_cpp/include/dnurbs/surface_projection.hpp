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
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"

namespace dnurbs {

// (u, v) of the foot point of x on s.
Eigen::Vector2d foot_parameters(const AnalyticSurface& s, const Eigen::Vector3d& x);

}  // namespace dnurbs
