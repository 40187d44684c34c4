// SPDX-License-Identifier: GPL-3.0-or-later
// The ball of the rounding radius touching three faces at a vertex (the C++
// path of geometry/corner_ball.py for three elementary or B-spline surfaces).  Its centre
// lies on the three offset surfaces c_i = S_i - side r n_i: Newton's method on
// x = (u1, v1, u2, v2, u3, v3) for
//   c1 - c2 = 0,  c1 - c3 = 0            (6 equations)
// side: +1 convex corner (the ball inside the material), -1 concave.
#pragma once
#include <Eigen/Dense>
#include <array>

#include "dnurbs/contact_surface.hpp"
#include "dnurbs/damped_newton.hpp"

namespace dnurbs {

struct CornerBallResult {
    NewtonResult<6> newton;                 // status, x, |residual|
    Eigen::Vector3d centre;                 // at newton.x when Converged
    std::array<Eigen::Vector3d, 3> points;  // contact point on each surface
    std::array<Eigen::Vector3d, 3> normals; // outward normal there
};

// tol: absolute (mm); corner_ball.py passes tol * max(1, radius).  Never throws.
CornerBallResult solve_corner_ball(const std::array<ContactSurface, 3>& surfaces, double radius,
                                   double side, const Eigen::Matrix<double, 6, 1>& guess, double tol,
                                   int max_iter) noexcept;

}  // namespace dnurbs
