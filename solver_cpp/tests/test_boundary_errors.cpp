// SPDX-License-Identifier: GPL-3.0-or-later
// The blend boundary checks: closed-form foot points against the points they
// were made from, and gap / angle / r_dk of a parabolic blend between two planes
// against its closed form.  (The blend nets' own evaluation, BSplineSurface
// with unit weights, is tested in test_bspline_surface.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dnurbs/boundary_errors.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/surface_projection.hpp"

using namespace dnurbs;
using Eigen::Vector3d;

namespace {

using Poles = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// A blend net as boundary_errors reads it: the core's B-spline surface, unit weights.
BSplineSurface blend_net(const std::vector<double>& tu, int pu, const std::vector<double>& tv, int pv,
                         const Poles& p) {
    const int nu = int(tu.size()) - pu - 1, nv = int(tv.size()) - pv - 1;
    return BSplineSurface(SplineDirection(tu, pu, nu, false), SplineDirection(tv, pv, nv, false), p,
                          Eigen::VectorXd::Ones(p.rows()), BSplineSurface::Sums::SpanRelative);
}

void expect_near(const Vector3d& a, const Vector3d& b, double tol) { EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose(); }

}  // namespace

TEST(SurfaceProjection, FootOfOffsetPoints) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Vector3d o(3, -2, 5);
    for (bool left : {false, true}) {
        const Vector3d x = r.col(0), y = left ? Vector3d(-r.col(1)) : Vector3d(r.col(1)), z = r.col(2);
        const std::vector<AnalyticSurface> surfaces{
            AnalyticSurface(SurfaceKind::Plane, o, x, y, z, 0, 0, 1),
            AnalyticSurface(SurfaceKind::Cylinder, o, x, y, z, 3, 0, 1),
            AnalyticSurface(SurfaceKind::Cone, o, x, y, z, 4, -0.54, 1),
            AnalyticSurface(SurfaceKind::Sphere, o, x, y, z, 2.5, 0, -1),
            AnalyticSurface(SurfaceKind::Torus, o, x, y, z, 5, 1.5, 1),
            AnalyticSurface(SurfaceKind::Torus, o, x, y, z, 2, 3, 1)};  // spindle: R < r
        for (const AnalyticSurface& s : surfaces)
            for (double u : {0.3, 2.0, 4.4, 6.1})
                for (double v : {-0.9, 0.2, 1.1})
                    for (double off : {-0.2, 0.0, 0.3}) {
                        OrientedFrame f;
                        ASSERT_TRUE(s.frame(u, v, f));
                        const Eigen::Vector2d uv = foot_parameters(s, f.s + off * f.n);
                        // the parameters may differ by whole turns; the foot point may not
                        expect_near(s.derivatives(uv[0], uv[1]).s, f.s, 1e-12);
                        EXPECT_GE(uv[0], 0.0);
                        EXPECT_LT(uv[0], 2 * M_PI + (s.kind() == SurfaceKind::Plane ? 10.0 : 0.0));
                    }
    }
}

namespace {

// A parabolic blend S(u, v) = (u, v, c v^2) over u in [0, 1] (degree 1 x
// quadratic Bezier) lifted by `lift` and its two faces: the plane z = 0 and
// the plane tangent to the blend at v = 1.
struct Parabola {
    double c, lift;
    BSplineSurface blend() const {
        Poles p(6, 3);
        for (int i = 0; i < 2; ++i) {
            p.row(i * 3 + 0) << i, 0, lift;
            p.row(i * 3 + 1) << i, 0.5, lift;
            p.row(i * 3 + 2) << i, 1, c + lift;
        }
        return blend_net({0, 0, 1, 1}, 1, {0, 0, 0, 1, 1, 1}, 2, p);
    }
    AnalyticSurface floor() const {
        return AnalyticSurface(SurfaceKind::Plane, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(),
                               Vector3d::UnitZ(), 0, 0, 1);
    }
    AnalyticSurface wall() const {
        const Vector3d y = Vector3d(0, 1, 2 * c).normalized();
        return AnalyticSurface(SurfaceKind::Plane, Vector3d(0, 1, c), Vector3d::UnitX(), y, Vector3d::UnitX().cross(y),
                               0, 0, 1);
    }
};

}  // namespace

TEST(BoundaryErrors, ParabolaBetweenPlanes) {
    const double c = 0.3, lift = 2e-6, radius = 2.0, offset = 0.1;
    const Parabola para{c, lift};
    const BSplineSurface blend = para.blend();
    const AnalyticSurface floor = para.floor(), wall = para.wall();
    BoundaryCheck check;
    check.face[0] = &floor;
    check.face[1] = &wall;
    check.offset = offset;
    check.radius = radius;
    check.g2 = true;
    const std::vector<BoundaryError> found = boundary_errors(blend, {0.1, 0.5, 0.9}, check);
    ASSERT_EQ(found.size(), 3u);
    // v = 0: lifted off the floor, parallel to it, curvature 2c; v = 1: the wall is
    // lifted too (its normal leans by atan 2c), curvature of the parabola there
    const double lean = std::atan(2 * c);
    const double gap = std::max(lift, lift * std::cos(lean));
    const double k0 = 2 * c, k1 = 2 * c / std::pow(1 + 4 * c * c, 1.5);
    const double r_dk = radius * std::max(std::abs(offset - k0), std::abs(offset - k1));
    for (const BoundaryError& e : found) {
        EXPECT_TRUE(e.ok);
        EXPECT_NEAR(e.gap, gap, 1e-15);
        EXPECT_NEAR(e.angle, 0.0, 1e-15);
        EXPECT_NEAR(e.r_dk, r_dk, 1e-12);
    }
    check.g2 = false;
    EXPECT_EQ(boundary_error(blend, 0.5, check).r_dk, 0.0);
}

TEST(BoundaryErrors, TiltedBoundaryAngle) {
    // the floor turned by 0.01 rad about the u direction: both gap and angle grow
    const Parabola para{0.3, 0.0};
    const BSplineSurface blend = para.blend();
    const double tilt = 0.01;
    const AnalyticSurface floor(SurfaceKind::Plane, Vector3d::Zero(), Vector3d::UnitX(),
                                Vector3d(0, std::cos(tilt), std::sin(tilt)), Vector3d(0, -std::sin(tilt), std::cos(tilt)),
                                0, 0, 1);
    const AnalyticSurface wall = para.wall();
    BoundaryCheck check;
    check.face[0] = &floor;
    check.face[1] = &wall;
    const BoundaryError e = boundary_error(blend, 0.5, check);
    EXPECT_TRUE(e.ok);
    EXPECT_NEAR(e.angle, tilt, 1e-14);
    EXPECT_NEAR(e.gap, 0.0, 1e-15);  // the line v = 0 still lies in the turned plane
}

TEST(BoundaryErrors, DegenerateSampleLeftToPython) {
    // both u rows alike: S_u = 0, no blend normal
    Poles p(6, 3);
    for (int i = 0; i < 2; ++i) {
        p.row(i * 3 + 0) << 0, 0, 0;
        p.row(i * 3 + 1) << 0, 0.5, 0;
        p.row(i * 3 + 2) << 0, 1, 0.3;
    }
    const BSplineSurface blend = blend_net({0, 0, 1, 1}, 1, {0, 0, 0, 1, 1, 1}, 2, p);
    const Parabola para{0.3, 0.0};
    const AnalyticSurface floor = para.floor(), wall = para.wall();
    BoundaryCheck check;
    check.face[0] = &floor;
    check.face[1] = &wall;
    EXPECT_FALSE(boundary_error(blend, 0.5, check).ok);
}
