// SPDX-License-Identifier: GPL-3.0-or-later
// The corner ball: a box corner's closed form, convex and concave, and a start
// that does not converge (a status, not an exception).  (Agreement with the
// Python path: tests/geometry/test_corner_ball.py.)
#include <gtest/gtest.h>

#include "dnurbs/corner_ball.hpp"

using namespace dnurbs;
using Eigen::Vector3d;

TEST(CornerBall, BoxCorner) {
    // the corner (20, 20, 20) of a box: the faces x = 20, y = 20, z = 20,
    // outward normals +x, +y, +z (S_u x S_v of each frame below)
    const Vector3d c(20, 20, 20), ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1), zero = Vector3d::Zero();
    const AnalyticSurface fx(SurfaceKind::Plane, c, ey, ez, zero, 0, 0, 1);
    const AnalyticSurface fy(SurfaceKind::Plane, c, ez, ex, zero, 0, 0, 1);
    const AnalyticSurface fz(SurfaceKind::Plane, c, ex, ey, zero, 0, 0, 1);
    Eigen::Matrix<double, 6, 1> guess;
    guess << -1, -2, -1.5, -0.5, -2, -1;
    for (double side : {1.0, -1.0}) {
        const double r = 3;
        const CornerBallResult b = solve_corner_ball({fx, fy, fz}, r, side, guess, 1e-12, 40);
        ASSERT_EQ(b.newton.status, NewtonStatus::Converged);
        // convex: r inside the material; concave (the same faces as a pocket's
        // corner): r outside
        EXPECT_LT((b.centre - (c - side * r * Vector3d(1, 1, 1))).norm(), 1e-12);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR((b.centre - b.points[size_t(i)]).norm(), r, 1e-12);
        EXPECT_LT((b.normals[0] - ex).norm(), 1e-15);
    }
    // two parallel faces: no corner, an exactly singular system
    const AnalyticSurface back(SurfaceKind::Plane, Vector3d(0, 20, 20), ey, ez, zero, 0, 0, -1);
    const CornerBallResult b = solve_corner_ball({fx, back, fz}, 3, 1.0, guess, 1e-12, 40);
    EXPECT_EQ(b.newton.status, NewtonStatus::Singular);
}
