// SPDX-License-Identifier: GPL-3.0-or-later
// The contact solvers' surface interface (contact_surface.hpp): an oriented
// B-spline's frame against central differences of its own points and normals
// (rational, inside and past the knot range), the orientation sign, and
// B-splines that reproduce a plane and a cylinder exactly giving the same ball
// as the AnalyticSurfaces (an independent closed form: the rim of a cylinder).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dnurbs/ball_contact.hpp"
#include "dnurbs/contact_surface.hpp"
#include "dnurbs/corner_ball.hpp"
#include "dnurbs/errors.hpp"

using namespace dnurbs;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Poles = Eigen::Matrix<double, Eigen::Dynamic, 3>;

namespace {

// A rational bicubic wavy patch over [0, 1]^2 with one interior knot each way.
OrientedBSpline wavy(double sign) {
    const std::vector<double> t = {0, 0, 0, 0, 0.45, 1, 1, 1, 1};
    const int n = 5;
    Poles poles(n * n, 3);
    Eigen::VectorXd w(n * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            poles.row(i * n + j) << 3.0 * i, 2.5 * j + 0.3 * i, 0.8 * std::sin(1.3 * i + 0.7 * j);
            w[i * n + j] = 1.0 + 0.3 * std::cos(1.1 * i - 0.6 * j);
        }
    return OrientedBSpline(
        BSplineSurface(SplineDirection(t, 3, n, false), SplineDirection(t, 3, n, false), poles, w), sign);
}

// The plane z = h as a bilinear B-spline over [0, 1]^2: S = (a u, b v, h);
// S_u x S_v = +z.
OrientedBSpline flat(double a, double b, double h, double sign) {
    const std::vector<double> t = {0, 0, 1, 1};
    Poles poles(4, 3);
    poles << 0, 0, h, 0, b, h, a, 0, h, a, b, h;
    return OrientedBSpline(
        BSplineSurface(SplineDirection(t, 1, 2, false), SplineDirection(t, 1, 2, false), poles,
                       Eigen::VectorXd::Ones(4)),
        sign);
}

// The quarter cylinder x^2 + y^2 = R^2, 0 <= angle <= pi/2, 0 <= z <= h as a
// rational quadratic in u times a line in v; S_u x S_v points outward.
OrientedBSpline quarter_cylinder(double R, double h) {
    const std::vector<double> tu = {0, 0, 0, 1, 1, 1}, tv = {0, 0, 1, 1};
    Poles poles(6, 3);
    Eigen::VectorXd w(6);
    const double c = std::sqrt(0.5);
    const Vector3d arc[3] = {{R, 0, 0}, {R, R, 0}, {0, R, 0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 2; ++j) {
            poles.row(i * 2 + j) = (arc[i] + Vector3d(0, 0, h * j)).transpose();
            w[i * 2 + j] = i == 1 ? c : 1.0;
        }
    return OrientedBSpline(
        BSplineSurface(SplineDirection(tu, 2, 3, false), SplineDirection(tv, 1, 2, false), poles, w), 1.0);
}

}  // namespace

TEST(ContactSurface, FrameAgainstCentralDifferences) {
    const OrientedBSpline s = wavy(-1.0);
    const double h = 1e-6;
    // inside, on the interior knot, and past the knot range (continued end spans)
    for (const auto& uv : {Eigen::Vector2d(0.3, 0.7), Eigen::Vector2d(0.45, 0.2), Eigen::Vector2d(-0.08, 1.06)}) {
        const double u = uv[0], v = uv[1];
        OrientedFrame f, up, um, vp, vm;
        ASSERT_TRUE(s.frame(u, v, f));
        ASSERT_TRUE(s.frame(u + h, v, up) && s.frame(u - h, v, um) && s.frame(u, v + h, vp) &&
                    s.frame(u, v - h, vm));
        EXPECT_LT((f.su - (up.s - um.s) / (2 * h)).norm(), 1e-7);
        EXPECT_LT((f.sv - (vp.s - vm.s) / (2 * h)).norm(), 1e-7);
        // on the knot u = 0.45 S_uuu jumps: the difference of n is then only O(h)
        const double tol_n = u == 0.45 ? 1e-5 : 1e-7;
        EXPECT_LT((f.nu - (up.n - um.n) / (2 * h)).norm(), tol_n);
        EXPECT_LT((f.nv - (vp.n - vm.n) / (2 * h)).norm(), 1e-7);
        EXPECT_NEAR(f.n.norm(), 1.0, 1e-14);
        EXPECT_NEAR(f.n.dot(f.su), 0.0, 1e-13);
        // sign -1: n = -(S_u x S_v) / |S_u x S_v|
        EXPECT_LT((f.n + f.su.cross(f.sv).normalized()).norm(), 1e-14);
        OffsetFrame o;
        ASSERT_TRUE(s.offset_frame(u, v, 0.4, o));
        EXPECT_LT((o.c - (f.s - 0.4 * f.n)).norm(), 1e-15);
        EXPECT_LT((o.cu - (f.su - 0.4 * f.nu)).norm(), 1e-15);
    }
}

TEST(ContactSurface, SameFrameThroughTheView) {
    const Vector3d o(0, 0, 2), x(1, 0, 0), y(0, 1, 0);
    const AnalyticSurface plane(SurfaceKind::Plane, o, x, y, Vector3d::Zero(), 0, 0, 1);
    const OrientedBSpline spline = flat(1, 1, 2, 1);
    OffsetFrame a, b;
    ASSERT_TRUE(ContactSurface(plane).offset_frame(0.3, 0.6, 0.5, a));
    ASSERT_TRUE(ContactSurface(spline).offset_frame(0.3, 0.6, 0.5, b));
    EXPECT_LT((a.c - b.c).norm(), 1e-15);
    EXPECT_LT((a.f.n - b.f.n).norm(), 1e-15);
}

TEST(ContactSurface, BadSign) {
    EXPECT_THROW(wavy(0.5), InvalidArgument);
}

TEST(ContactSurface, CollapsedEdgeIsDegenerate) {
    // all poles of the u = 0 row at one point: S_v = 0 there
    const std::vector<double> t = {0, 0, 1, 1};
    Poles poles(4, 3);
    poles << 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0;
    const OrientedBSpline s(BSplineSurface(SplineDirection(t, 1, 2, false), SplineDirection(t, 1, 2, false), poles,
                                           Eigen::VectorXd::Ones(4)),
                            1.0);
    OrientedFrame f;
    EXPECT_FALSE(s.frame(0.0, 0.5, f));
    EXPECT_TRUE(s.frame(0.5, 0.5, f));
    const BallContactResult b = solve_ball(s, s, 0.5, 1.0, Vector3d::Zero(), Vector3d(1, 0, 0),
                                           Vector4d(0.0, 0.5, 0.5, 0.5), 1e-12, 40);
    EXPECT_EQ(b.newton.status, NewtonStatus::Degenerate);
}

// A cylinder's top rim (convex, the ball inside): the ball's centre is at
// radius R - r, height h - r in the section plane through the z axis at angle
// theta; the same from the analytic cylinder and plane, from their B-spline
// forms, and from any mix.
TEST(ContactSurface, CylinderRimAsBSplines) {
    const double R = 4.0, h = 6.0, r = 0.8, theta = 0.6;
    const Vector3d o(0, 0, 0), X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    const AnalyticSurface cyl(SurfaceKind::Cylinder, o, X, Y, Z, R, 0, 1);
    const AnalyticSurface top(SurfaceKind::Plane, Vector3d(0, 0, h), X, Y, Vector3d::Zero(), 0, 0, 1);
    const OrientedBSpline cyl_b = quarter_cylinder(R, h), top_b = flat(R, R, h, 1);
    const Vector3d axis(-std::sin(theta), std::cos(theta), 0);
    const Vector3d centre((R - r) * std::cos(theta), (R - r) * std::sin(theta), h - r);
    // guesses near the answer in each parametrization (the arc's u is not the angle)
    const Vector4d g_aa(theta + 0.1, h - 0.3, 2.5, 1.5), g_bb(0.35, 0.9, 0.7, 0.4);
    const Vector4d g_ab(theta + 0.1, h - 0.3, 0.7, 0.4), g_ba(0.35, 0.9, 2.5, 1.5);
    const BallContactResult results[4] = {
        solve_ball(cyl, top, r, 1.0, o, axis, g_aa, 1e-12, 40),
        solve_ball(cyl_b, top_b, r, 1.0, o, axis, g_bb, 1e-12, 40),
        solve_ball(cyl, top_b, r, 1.0, o, axis, g_ab, 1e-12, 40),
        solve_ball(cyl_b, top, r, 1.0, o, axis, g_ba, 1e-12, 40)};
    for (const BallContactResult& b : results) {
        ASSERT_EQ(b.newton.status, NewtonStatus::Converged);
        EXPECT_LT((b.center - centre).norm(), 1e-11);
        EXPECT_LT((b.p1 - Vector3d(R * std::cos(theta), R * std::sin(theta), h - r)).norm(), 1e-11);
        EXPECT_LT((b.p2 - Vector3d((R - r) * std::cos(theta), (R - r) * std::sin(theta), h)).norm(), 1e-11);
        EXPECT_LT((b.n2 - Z).norm(), 1e-12);
        EXPECT_LT((b.center - results[0].center).norm(), 1e-12);
    }
}

// The corner of a box x, y, z >= 0 seen from inside (convex): the ball of
// radius r sits at (r, r, r); two faces B-spline planes, one analytic.
TEST(ContactSurface, CornerBallOnMixedFaces) {
    const double r = 0.7;
    // z = 0 face outward -z: S = (u, v, 0) has S_u x S_v = +z, so sign -1
    const OrientedBSpline bottom = flat(5, 5, 0, -1);
    // x = 0 face outward -x: S = O + u Y + v Z, Y x Z = +x, sign -1
    const AnalyticSurface left(SurfaceKind::Plane, Vector3d::Zero(), Vector3d(0, 1, 0), Vector3d(0, 0, 1),
                               Vector3d::Zero(), 0, 0, -1);
    // y = 0 face outward -y: a bilinear patch S = (5 v, 0, 5 u): S_u x S_v = (0, 0, 5) x (5, 0, 0) = +25 y, sign -1
    const std::vector<double> t = {0, 0, 1, 1};
    Poles poles(4, 3);
    poles << 0, 0, 0, 5, 0, 0, 0, 0, 5, 5, 0, 5;
    const OrientedBSpline front(BSplineSurface(SplineDirection(t, 1, 2, false), SplineDirection(t, 1, 2, false),
                                               poles, Eigen::VectorXd::Ones(4)),
                                -1.0);
    Eigen::Matrix<double, 6, 1> guess;
    guess << 0.2, 0.2, 1.0, 1.0, 0.2, 0.2;
    const CornerBallResult b = solve_corner_ball({bottom, left, front}, r, 1.0, guess, 1e-12, 40);
    ASSERT_EQ(b.newton.status, NewtonStatus::Converged);
    EXPECT_LT((b.centre - Vector3d(r, r, r)).norm(), 1e-12);
    EXPECT_LT((b.points[0] - Vector3d(r, r, 0)).norm(), 1e-12);
    EXPECT_LT((b.normals[2] - Vector3d(0, -1, 0)).norm(), 1e-12);
}
