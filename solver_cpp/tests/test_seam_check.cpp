// SPDX-License-Identifier: GPL-3.0-or-later
// The seam measurement (foot_point.hpp, seam_check.hpp) against closed forms:
// feet of points on and off a cylinder and a B-spline surface, a plane meeting a
// cylinder tangentially (a rolling-ball fillet: G1, r dk = 1), two planes at a
// known angle (sharp), the degenerate normal at a cone's apex, a start the
// projection cannot leave, and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "dnurbs/errors.hpp"
#include "dnurbs/seam_check.hpp"

using namespace dnurbs;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

const Vector3d O(0, 0, 0), X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
const double kSmooth = std::cos(M_PI / 180.0);

// n samples along the line x = R, y = 0 (the cylinder's contact with the
// plane x = R), z from 0.5 to 4.5
SeamSamples line_samples(int n, double R) {
    SeamSamples s;
    s.points.resize(n, 3);
    s.tangents.resize(n, 3);
    s.starts_a.resize(n, 2);
    s.starts_b.resize(n, 2);
    for (int k = 0; k < n; ++k) {
        const double z = 0.5 + 4.0 * k / (n - 1);
        s.points.row(k) << R, 0, z;
        s.tangents.row(k) << 0, 0, 1;
        s.starts_a.row(k) << 0.0, z;  // plane x = R: O' + u Y + v Z
        s.starts_b.row(k) << 0.0, z;  // cylinder: u = 0 is the +X side
    }
    return s;
}

}  // namespace

TEST(FootPoint, CylinderAndBSplineFeet) {
    const AnalyticSurface cyl(SurfaceKind::Cylinder, O, X, Y, Z, 2.0, 0.0, 1.0);
    const FaceSurface face(cyl);
    // a point on the cylinder from a start 0.3 rad and 0.4 mm away
    const Vector3d x(2.0 * std::cos(0.9), 2.0 * std::sin(0.9), 0.7);
    FootPoint f;
    ASSERT_TRUE(foot_point(face, x, 0.6, 1.1, f));
    EXPECT_NEAR(f.u, 0.9, 1e-12);
    EXPECT_NEAR(f.v, 0.7, 1e-12);
    EXPECT_LT((f.point - x).norm(), 1e-12);
    // 1e-10 mm off (an edge within its tolerance): the radial foot
    const Vector3d off = x + Vector3d(std::cos(0.9), std::sin(0.9), 0) * 1e-10;
    ASSERT_TRUE(foot_point(face, off, 0.6, 1.1, f));
    EXPECT_LT((f.point - x).norm(), 1e-12);
    // far off, Gauss-Newton only creeps (the residual does not vanish): not
    // converged in 30 steps, as in the checker, whose caller then asks OCCT
    EXPECT_FALSE(foot_point(face, x * 1.45, 0.6, 1.1, f));
    // a start on the surface at x is its own foot, untouched
    const Vector3d on(2.0 * std::cos(0.4), 2.0 * std::sin(0.4), 1.5);
    ASSERT_TRUE(foot_point(face, on, 0.4, 1.5, f));
    EXPECT_EQ(f.u, 0.4);
    EXPECT_EQ(f.v, 1.5);

    // a bicubic patch z = sum N_i M_j h_ij: its point at (0.37, 0.58) from a start
    // away, then 1e-10 mm along its normal
    Eigen::Matrix<double, Eigen::Dynamic, 3> poles(16, 3);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) poles.row(i * 4 + j) << i / 3.0, j / 3.0, 0.3 * std::sin(i + 2.0 * j);
    const std::vector<double> t = {0, 0, 0, 0, 1, 1, 1, 1};
    const BSplineSurface patch(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), poles,
                               Eigen::VectorXd::Ones(16));
    const SurfaceDerivatives d = patch.derivatives(0.37, 0.58);
    const Vector3d n = d.su.cross(d.sv).normalized();
    for (double offset : {0.0, 1e-10}) {
        ASSERT_TRUE(foot_point(FaceSurface(patch), d.s + offset * n, 0.3, 0.5, f));
        EXPECT_NEAR(f.u, 0.37, 1e-11);
        EXPECT_NEAR(f.v, 0.58, 1e-11);
    }
}

TEST(SeamCheck, PlaneMeetsCylinderTangentially) {
    const double R = 2.0;
    // plane x = R, normal +X (X' = Y, Y' = Z: S_u x S_v = +X); cylinder radius R, outward +X there
    const AnalyticSurface plane(SurfaceKind::Plane, Vector3d(R, 0, 0), Y, Z, X, 0.0, 0.0, 1.0);
    const AnalyticSurface cyl(SurfaceKind::Cylinder, O, X, Y, Z, R, 0.0, 1.0);
    const SeamMeasure m = measure_seam({FaceSurface(plane), 1.0}, {FaceSurface(cyl), 1.0}, line_samples(9, R), kSmooth);
    ASSERT_EQ(m.status, SeamStatus::Measured);
    EXPECT_LT(m.gap, 1e-14);
    EXPECT_LT(m.angle, 1e-12);
    EXPECT_TRUE(m.smooth);
    ASSERT_EQ(m.kappa_a.size(), 9u);
    for (size_t k = 0; k < 9; ++k) {
        EXPECT_NEAR(m.kappa_a[k], 0.0, 1e-14);
        EXPECT_NEAR(m.kappa_b[k], -1.0 / R, 1e-14);  // convex toward +X: curving away from n
    }
    EXPECT_NEAR(R * m.dk, 1.0, 1e-13);  // the rolling ball's jump
    // the cylinder's face Reversed: normals opposite, a sharp (180 degree) seam
    const SeamMeasure r = measure_seam({FaceSurface(plane), 1.0}, {FaceSurface(cyl), -1.0}, line_samples(9, R), kSmooth);
    EXPECT_FALSE(r.smooth);
    EXPECT_NEAR(r.angle, 180.0, 1e-10);
    EXPECT_TRUE(r.kappa_a.empty());
}

TEST(SeamCheck, TwoPlanesAtAKnownAngle) {
    // z = 0 (normal +Z) and the plane through the x axis tilted by 30 degrees
    const double a = M_PI / 6;
    const Vector3d y2(0, std::cos(a), std::sin(a));
    const AnalyticSurface p1(SurfaceKind::Plane, O, X, Y, Z, 0, 0, 1.0);
    const AnalyticSurface p2(SurfaceKind::Plane, O, X, y2, X.cross(y2), 0, 0, 1.0);
    SeamSamples s;
    s.points.resize(4, 3);
    s.tangents.resize(4, 3);
    s.starts_a.resize(4, 2);
    s.starts_b.resize(4, 2);
    for (int k = 0; k < 4; ++k) {
        s.points.row(k) << k + 0.5, 0, 0;
        s.tangents.row(k) << 1, 0, 0;
        s.starts_a.row(k) << k + 0.5, 0;
        s.starts_b.row(k) << k + 0.4, 0.1;  // off the foot: Newton finds it
    }
    const SeamMeasure m = measure_seam({FaceSurface(p1), 1.0}, {FaceSurface(p2), 1.0}, s, kSmooth);
    ASSERT_EQ(m.status, SeamStatus::Measured);
    EXPECT_NEAR(m.angle, 30.0, 1e-12);
    EXPECT_LT(m.gap, 1e-14);
    EXPECT_FALSE(m.smooth);
}

TEST(SeamCheck, DegenerateNormalAndStuckProjectionAreReported) {
    // a seam point at a cone's apex: S_u vanishes there (radius 0 at v = 0)
    const AnalyticSurface cone(SurfaceKind::Cone, O, X, Y, Z, 0.0, 0.5, 1.0);
    const AnalyticSurface plane(SurfaceKind::Plane, O, X, Y, Z, 0, 0, 1.0);
    SeamSamples s;
    s.points.resize(1, 3);
    s.tangents.resize(1, 3);
    s.starts_a.resize(1, 2);
    s.starts_b.resize(1, 2);
    s.points.row(0) << 0, 0, 0;
    s.tangents.row(0) << 1, 0, 0;
    s.starts_a.row(0) << 0, 0;
    s.starts_b.row(0) << 0.3, 0.0;
    const SeamMeasure m = measure_seam({FaceSurface(plane), 1.0}, {FaceSurface(cone), 1.0}, s, kSmooth);
    EXPECT_EQ(m.status, SeamStatus::Degenerate);
    EXPECT_EQ(m.sample, 0);
    // a point off the cone started at the apex: the first fundamental form is
    // singular there and no previous foot exists
    s.points.row(0) << 0.2, 0, 0.1;
    s.starts_a.row(0) << 0.3, 0.0;
    const SeamMeasure stuck = measure_seam({FaceSurface(cone), 1.0}, {FaceSurface(plane), 1.0}, s, kSmooth);
    EXPECT_EQ(stuck.status, SeamStatus::NoFoot);
}

TEST(SeamCheck, BadSamplesAreRejected) {
    const AnalyticSurface plane(SurfaceKind::Plane, O, X, Y, Z, 0, 0, 1.0);
    const SeamSide side{FaceSurface(plane), 1.0};
    SeamSamples s = line_samples(3, 1.0);
    EXPECT_NO_THROW(measure_seam(side, side, s, kSmooth));
    SeamSamples short_starts = s;
    short_starts.starts_b.resize(2, 2);
    EXPECT_THROW(measure_seam(side, side, short_starts, kSmooth), InvalidArgument);
    SeamSamples nan = s;
    nan.points(1, 2) = std::nan("");
    EXPECT_THROW(measure_seam(side, side, nan, kSmooth), InvalidArgument);
    EXPECT_THROW(measure_seam(side, side, SeamSamples(), kSmooth), InvalidArgument);
    EXPECT_THROW(measure_seam(side, {FaceSurface(plane), 0.5}, s, kSmooth), InvalidArgument);
    EXPECT_THROW(measure_seam(side, side, s, 2.0), InvalidArgument);
}
