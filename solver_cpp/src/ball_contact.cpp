// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/ball_contact.hpp"

namespace dnurbs {

BallContactResult solve_ball(const ContactSurface& s1, const ContactSurface& s2, double radius, double side,
                             const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                             const Eigen::Vector4d& guess, double tol, int max_iter) noexcept {
    const double offset = side * radius;
    OffsetFrame a, b;
    // The system of contact.py's _residual_and_jacobian; a and b keep the
    // offset points of the last evaluation.
    auto system = [&](const Eigen::Vector4d& x, Eigen::Vector4d& r, Eigen::Matrix4d& j) {
        if (!s1.offset_frame(x(0), x(1), offset, a) || !s2.offset_frame(x(2), x(3), offset, b)) return false;
        r.head<3>() = a.c - b.c;
        r(3) = (a.c - origin).dot(axis);
        j.block<3, 1>(0, 0) = a.cu;
        j.block<3, 1>(0, 1) = a.cv;
        j.block<3, 1>(0, 2) = -b.cu;
        j.block<3, 1>(0, 3) = -b.cv;
        j(3, 0) = a.cu.dot(axis);
        j(3, 1) = a.cv.dot(axis);
        j(3, 2) = 0.0;
        j(3, 3) = 0.0;
        return true;
    };
    BallContactResult out;
    out.newton = damped_newton<4>(system, guess, tol, max_iter);
    if (out.newton.status == NewtonStatus::Converged) {
        // a and b hold the last evaluation, which damped_newton happens to make
        // at the accepted x; evaluating there again (deterministic, the same
        // numbers) does not rely on that order
        Eigen::Vector4d r;
        Eigen::Matrix4d j;
        system(out.newton.x, r, j);
        out.center = a.c;
        out.p1 = a.f.s;
        out.n1 = a.f.n;
        out.p2 = b.f.s;
        out.n2 = b.f.n;
    }
    return out;
}

}  // namespace dnurbs
