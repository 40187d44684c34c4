// SPDX-License-Identifier: GPL-3.0-or-later
// The rolling ball of a rounding in one cross-section plane (the C++ path of
// geometry/contact.py for two elementary or B-spline surfaces).  The ball's centre lies on
// both offset surfaces c_i = S_i - side r n_i and in the plane (origin, axis):
// Newton's method on x = (u1, v1, u2, v2) for
//   c1(u1, v1) - c2(u2, v2) = 0          (3 equations)
//   (c1(u1, v1) - origin) . axis = 0      (1 equation)
// side: +1 convex edge (the ball inside the material), -1 concave.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/contact_surface.hpp"
#include "dnurbs/damped_newton.hpp"

namespace dnurbs {

struct BallContactResult {
    NewtonResult<4> newton;                 // status, x (u1, v1, u2, v2), |residual|
    Eigen::Vector3d center, p1, n1, p2, n2; // at newton.x when Converged
};

// tol: absolute (mm); contact.py passes tol * max(1, radius).  Never throws.
BallContactResult solve_ball(const ContactSurface& s1, const ContactSurface& s2, double radius, double side,
                             const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                             const Eigen::Vector4d& guess, double tol, int max_iter) noexcept;

}  // namespace dnurbs
