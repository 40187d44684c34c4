// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/corner_ball.hpp"

namespace dnurbs {

CornerBallResult solve_corner_ball(const std::array<ContactSurface, 3>& surfaces, double radius,
                                   double side, const Eigen::Matrix<double, 6, 1>& guess, double tol,
                                   int max_iter) noexcept {
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    using Mat6 = Eigen::Matrix<double, 6, 6>;
    const double offset = side * radius;
    std::array<OffsetFrame, 3> f;
    // The system of corner_ball.py: rows 0-2 c1 - c2, rows 3-5 c1 - c3.
    auto system = [&](const Vec6& x, Vec6& r, Mat6& j) {
        for (int i = 0; i < 3; ++i)
            if (!surfaces[size_t(i)].offset_frame(x(2 * i), x(2 * i + 1), offset, f[size_t(i)])) return false;
        r.head<3>() = f[0].c - f[1].c;
        r.tail<3>() = f[0].c - f[2].c;
        j.setZero();
        for (int rows : {0, 3}) {
            j.block<3, 1>(rows, 0) = f[0].cu;
            j.block<3, 1>(rows, 1) = f[0].cv;
        }
        for (int i = 1; i < 3; ++i) {
            j.block<3, 1>(3 * (i - 1), 2 * i) = -f[size_t(i)].cu;
            j.block<3, 1>(3 * (i - 1), 2 * i + 1) = -f[size_t(i)].cv;
        }
        return true;
    };
    CornerBallResult out;
    out.newton = damped_newton<6>(system, guess, tol, max_iter);
    if (out.newton.status == NewtonStatus::Converged) {
        // evaluated at the accepted x again, as in ball_contact.cpp
        Vec6 r;
        Mat6 j;
        system(out.newton.x, r, j);
        out.centre = f[0].c;
        for (size_t i = 0; i < 3; ++i) {
            out.points[i] = f[i].f.s;
            out.normals[i] = f[i].f.n;
        }
    }
    return out;
}

}  // namespace dnurbs
