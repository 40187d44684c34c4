// SPDX-License-Identifier: GPL-3.0-or-later
// The rolling-ball contact: closed forms (a planar wedge, a cylinder's rim) and
// the failure statuses (parallel planes, out of iterations, a degenerate start),
// which are returned, never thrown.  (Agreement with the Python path:
// tests/geometry/test_contact.py.)
#include <gtest/gtest.h>

#include <cmath>

#include "dnurbs/ball_contact.hpp"

using namespace dnurbs;
using Eigen::Vector3d;
using Eigen::Vector4d;

namespace {

// The wedge of interior angle `angle` along the z axis: face 1 the plane y = 0
// (x >= 0), face 2 through the z axis at `angle` from it; outward normals.
struct Wedge {
    AnalyticSurface s1, s2;
};

Wedge wedge(double angle) {
    const Vector3d o(0, 0, 0), z(0, 0, 1), d(std::cos(angle), std::sin(angle), 0);
    // face 1: S = u X + v Y with X = +x, Y = +z: S_u x S_v = -y, outward (below)
    AnalyticSurface s1(SurfaceKind::Plane, o, Vector3d(1, 0, 0), z, Vector3d::Zero(), 0, 0, 1);
    // face 2: S = u d + v z: S_u x S_v = d x z points into the material, so the
    // face is Reversed (sign -1)
    AnalyticSurface s2(SurfaceKind::Plane, o, d, z, Vector3d::Zero(), 0, 0, -1);
    return {s1, s2};
}

}  // namespace

TEST(BallContact, PlanarWedge) {
    for (double deg : {30.0, 60.0, 90.0, 120.0, 150.0}) {
        const double a = deg * M_PI / 180, r = 1.7;
        const Wedge w = wedge(a);
        const BallContactResult b =
            solve_ball(w.s1, w.s2, r, 1.0, Vector3d(0, 0, 2.5), Vector3d(0, 0, 1), Vector4d(1, 2, 1, 2), 1e-12, 40);
        ASSERT_EQ(b.newton.status, NewtonStatus::Converged) << deg;
        // contact lines r cot(angle / 2) from the edge, in the plane z = 2.5
        const double along = r / std::tan(a / 2);
        EXPECT_NEAR(b.newton.x(0), along, 1e-12);
        EXPECT_NEAR(b.newton.x(2), along, 1e-12);
        EXPECT_NEAR(b.newton.x(1), 2.5, 1e-12);
        EXPECT_NEAR((b.center - b.p1).norm(), r, 1e-12);
        EXPECT_NEAR((b.center - b.p2).norm(), r, 1e-12);
        EXPECT_LT((b.center - (b.p1 - r * b.n1)).norm(), 1e-12);
        EXPECT_LE(b.newton.residual, 1e-12);
    }
}

TEST(BallContact, CylinderRim) {
    // the top rim of a cylinder of radius 10: centre (10 - r) from the axis, r below
    const Vector3d o(0, 0, 20), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    AnalyticSurface top(SurfaceKind::Plane, o, x, y, z, 0, 0, 1);
    AnalyticSurface wall(SurfaceKind::Cylinder, Vector3d::Zero(), x, y, z, 10, 0, 1);
    const double r = 2, phi = 0.8;
    const Vector3d origin(10 * std::cos(phi), 10 * std::sin(phi), 20), axis(-std::sin(phi), std::cos(phi), 0);
    const BallContactResult b = solve_ball(top, wall, r, 1.0, origin, axis, Vector4d(7, 6, 0.7, 19), 1e-12, 40);
    ASSERT_EQ(b.newton.status, NewtonStatus::Converged);
    EXPECT_LT((b.center - Vector3d(8 * std::cos(phi), 8 * std::sin(phi), 18)).norm(), 1e-12);
    EXPECT_NEAR(b.newton.x(2), phi, 1e-12);
    EXPECT_NEAR(b.newton.x(3), 18, 1e-12);
}

TEST(BallContact, FailuresAreStatuses) {
    const Vector3d o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    AnalyticSurface floor(SurfaceKind::Plane, o, x, y, z, 0, 0, 1);
    AnalyticSurface ceiling(SurfaceKind::Plane, Vector3d(0, 0, 5), x, y, z, 0, 0, 1);
    // parallel planes: the offsets never meet, the Jacobian is exactly singular
    BallContactResult b = solve_ball(floor, ceiling, 1, 1.0, o, x, Vector4d(0, 0, 0, 0), 1e-12, 40);
    EXPECT_EQ(b.newton.status, NewtonStatus::Singular);
    // out of iterations: one step on a cylinder from far off (a planar wedge is
    // linear, one step solves it, yet max_iter = 1 reports Stalled there too, as
    // newton.py does: convergence is only tested before a step)
    AnalyticSurface wall(SurfaceKind::Cylinder, o, x, y, z, 10, 0, 1);
    b = solve_ball(ceiling, wall, 2, 1.0, Vector3d(10, 0, 5), y, Vector4d(7, 1, 0.9, 1), 1e-12, 1);
    EXPECT_EQ(b.newton.status, NewtonStatus::Stalled);
    EXPECT_GT(b.newton.residual, 1e-6);
    const Wedge w = wedge(M_PI / 2);
    b = solve_ball(w.s1, w.s2, 1, 1.0, o, z, Vector4d(40, 3, -30, 7), 1e-12, 1);
    EXPECT_EQ(b.newton.status, NewtonStatus::Stalled);
    EXPECT_LT(b.newton.residual, 1e-12);
    // starting at a cone's apex, where there is no normal
    AnalyticSurface apex(SurfaceKind::Cone, o, x, y, z, 0, 0.6, 1);
    b = solve_ball(apex, floor, 0.5, 1.0, Vector3d(0, 0, 3), x, Vector4d(1, 0, 0.5, 0.5), 1e-12, 40);
    EXPECT_EQ(b.newton.status, NewtonStatus::Degenerate);
}
