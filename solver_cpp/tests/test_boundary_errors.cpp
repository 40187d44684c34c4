// SPDX-License-Identifier: GPL-3.0-or-later
// The blend boundary checks: spline surface derivatives against a polynomial the
// net reproduces exactly and against central differences (open and periodic u),
// closed-form foot points against the points they were made from, and gap /
// angle / r_dk of a parabolic blend between two planes against its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dnurbs/boundary_errors.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/surface_projection.hpp"

using namespace dnurbs;
using Eigen::Vector3d;

namespace {

// Greville abscissae of a knot vector: sum of `degree` consecutive knots / degree.
std::vector<double> greville(const std::vector<double>& t, int degree, int n) {
    std::vector<double> g(size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
        for (int k = 1; k <= degree; ++k) g[size_t(i)] += t[size_t(i + k)];
        g[size_t(i)] /= degree;
    }
    return g;
}

// Clamped cubic x quadratic net with poles (xi_i, eta_j, xi_i eta_j): by linear
// precision it is exactly S(u, v) = (u, v, u v).
SplineSurface bilinear_net() {
    const std::vector<double> tu{0, 0, 0, 0, 0.4, 1.1, 2, 2, 2, 2}, tv{-1, -1, -1, 0.5, 1, 1, 1};
    const int nu = 6, nv = 4;
    const std::vector<double> gu = greville(tu, 3, nu), gv = greville(tv, 2, nv);
    SplineSurface::Poles p(nu * nv, 3);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) p.row(i * nv + j) << gu[size_t(i)], gv[size_t(j)], gu[size_t(i)] * gv[size_t(j)];
    return SplineSurface(KnotVector(tu, 3, nu, false), KnotVector(tv, 2, nv, false), p);
}

// Periodic quintic in u (7 poles, uneven flat knots) x clamped quartic in v.
SplineSurface periodic_net() {
    const std::vector<double> tu{0.0, 0.7, 1.5, 2.0, 3.1, 3.9, 4.4, 5.0};
    const std::vector<double> tv{0, 0, 0, 0, 0, 1, 1, 1, 1, 1};
    const int nu = 7, nv = 5;
    SplineSurface::Poles p(nu * nv, 3);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double a = 2 * M_PI * i / nu;
            p.row(i * nv + j) << (10 + j) * std::cos(a), (10 + j) * std::sin(a), 3.0 * j * j + std::sin(3.0 * i);
        }
    return SplineSurface(KnotVector(tu, 5, nu, true), KnotVector(tv, 4, nv, false), p);
}

void expect_near(const Vector3d& a, const Vector3d& b, double tol) { EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose(); }

void expect_differences(const SplineSurface& s, double u, double v) {
    const double h = 1e-5;
    const SurfaceDerivatives d = s.derivatives(u, v);
    const SurfaceDerivatives up = s.derivatives(u + h, v), um = s.derivatives(u - h, v);
    const SurfaceDerivatives vp = s.derivatives(u, v + h), vm = s.derivatives(u, v - h);
    const double tol = 1e-6 * (1 + d.s.norm());
    expect_near(d.su, (up.s - um.s) / (2 * h), tol);
    expect_near(d.sv, (vp.s - vm.s) / (2 * h), tol);
    expect_near(d.suu, (up.su - um.su) / (2 * h), tol);
    expect_near(d.suv, (vp.su - vm.su) / (2 * h), tol);
    expect_near(d.suv, (up.sv - um.sv) / (2 * h), tol);
    expect_near(d.svv, (vp.sv - vm.sv) / (2 * h), tol);
}

}  // namespace

TEST(SplineSurface, ReproducesBilinearPolynomial) {
    const SplineSurface s = bilinear_net();
    for (double u : {0.0, 0.3, 0.4, 1.7, 2.0})
        for (double v : {-1.0, -0.2, 0.5, 1.0}) {
            const SurfaceDerivatives d = s.derivatives(u, v);
            expect_near(d.s, Vector3d(u, v, u * v), 1e-13);
            expect_near(d.su, Vector3d(1, 0, v), 1e-13);
            expect_near(d.sv, Vector3d(0, 1, u), 1e-13);
            expect_near(d.suu, Vector3d::Zero(), 1e-12);
            expect_near(d.suv, Vector3d(0, 0, 1), 1e-12);
            expect_near(d.svv, Vector3d::Zero(), 1e-12);
        }
}

TEST(SplineSurface, DerivativesAgainstDifferences) {
    const SplineSurface open = bilinear_net(), closed = periodic_net();
    for (double u : {0.25, 0.9, 1.6})
        for (double v : {-0.6, 0.1, 0.8}) expect_differences(open, u, v);
    for (double u : {-0.3, 0.2, 2.6, 4.8, 7.2})
        for (double v : {0.1, 0.5, 0.9}) expect_differences(closed, u, v);
}

TEST(SplineSurface, PeriodicInU) {
    const SplineSurface s = periodic_net();
    for (double u : {0.2, 1.9, 4.1}) {
        const SurfaceDerivatives a = s.derivatives(u, 0.3), b = s.derivatives(u + 5.0, 0.3);
        expect_near(a.s, b.s, 1e-12);
        expect_near(a.suu, b.suu, 1e-10);
    }
}

TEST(SplineSurface, RejectsBadNets) {
    const std::vector<double> t{0, 0, 1, 1};
    SplineSurface::Poles three(3, 3);
    three.setZero();
    EXPECT_THROW(SplineSurface(KnotVector(t, 1, 2, false), KnotVector(t, 1, 2, false), three), InvalidArgument);
    SplineSurface::Poles bad(4, 3);
    bad.setZero();
    bad(2, 1) = std::nan("");
    EXPECT_THROW(SplineSurface(KnotVector(t, 1, 2, false), KnotVector(t, 1, 2, false), bad), InvalidArgument);
}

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
    SplineSurface blend() const {
        SplineSurface::Poles p(6, 3);
        for (int i = 0; i < 2; ++i) {
            p.row(i * 3 + 0) << i, 0, lift;
            p.row(i * 3 + 1) << i, 0.5, lift;
            p.row(i * 3 + 2) << i, 1, c + lift;
        }
        return SplineSurface(KnotVector({0, 0, 1, 1}, 1, 2, false), KnotVector({0, 0, 0, 1, 1, 1}, 2, 3, false), p);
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
    const SplineSurface blend = para.blend();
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
    const SplineSurface blend = para.blend();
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
    SplineSurface::Poles p(6, 3);
    for (int i = 0; i < 2; ++i) {
        p.row(i * 3 + 0) << 0, 0, 0;
        p.row(i * 3 + 1) << 0, 0.5, 0;
        p.row(i * 3 + 2) << 0, 1, 0.3;
    }
    const SplineSurface blend(KnotVector({0, 0, 1, 1}, 1, 2, false), KnotVector({0, 0, 0, 1, 1, 1}, 2, 3, false), p);
    const Parabola para{0.3, 0.0};
    const AnalyticSurface floor = para.floor(), wall = para.wall();
    BoundaryCheck check;
    check.face[0] = &floor;
    check.face[1] = &wall;
    EXPECT_FALSE(boundary_error(blend, 0.5, check).ok);
}
