// SPDX-License-Identifier: GPL-3.0-or-later
// B-spline surfaces (bspline_surface.hpp): derivatives against central
// differences of the values (open, periodic, rational, degree 11, and the
// blend nets of boundary_errors: clamped and periodic quintic, unit weights),
// exact reproduction of u, v and u v from Greville poles (the high-degree
// basis), a rational circle's radius, both ways of summing agreeing, and bad
// input rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dnurbs/bspline_surface.hpp"
#include "dnurbs/errors.hpp"

using namespace dnurbs;
using Eigen::Vector3d;
using Poles = Eigen::Matrix<double, Eigen::Dynamic, 3>;

namespace {

// Open (clamped) knots over [0, 1] with `inner` uneven interior knots.
std::vector<double> open_knots(int p, int inner) {
    std::vector<double> t(size_t(p + 1), 0.0);
    for (int k = 1; k <= inner; ++k) t.push_back(std::pow(double(k) / (inner + 1), 1.3));
    t.insert(t.end(), size_t(p + 1), 1.0);
    return t;
}

// Greville abscissa of basis function i: the mean of its p interior knots.
double greville(const std::vector<double>& t, int p, int i) {
    double s = 0;
    for (int k = 1; k <= p; ++k) s += t[size_t(i + k)];
    return s / p;
}

// poles (xi_i, eta_j, c xi_i eta_j + wiggle): S = (u, v, c u v) exactly when
// wiggle is 0 (linear precision of the B-spline basis in each direction)
BSplineSurface greville_surface(int pu, int pv, int inner_u, int inner_v, double wiggle, bool rational,
                                BSplineSurface::Sums sums = BSplineSurface::Sums::AsOpenCascade) {
    const std::vector<double> tu = open_knots(pu, inner_u), tv = open_knots(pv, inner_v);
    const int nu = pu + 1 + inner_u, nv = pv + 1 + inner_v;
    Poles poles(nu * nv, 3);
    Eigen::VectorXd w(nu * nv);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double x = greville(tu, pu, i), y = greville(tv, pv, j);
            poles.row(i * nv + j) << x, y, 0.7 * x * y + wiggle * std::sin(3.0 * i + j);
            w[i * nv + j] = rational ? 1.0 + 0.4 * std::cos(1.7 * i - 0.9 * j) : 1.0;
        }
    return BSplineSurface(SplineDirection(tu, pu, nu, false), SplineDirection(tv, pv, nv, false), poles, w, sums);
}

// A periodic cubic direction in u (9 poles on a wavy ring), open quadratic in v.
BSplineSurface periodic_surface() {
    const int nu = 9, nv = 4, p = 3;
    std::vector<double> tu;
    for (int k = 0; k <= nu; ++k) tu.push_back(k == 4 ? 0.41 : double(k) / nu);  // one period, uneven
    const std::vector<double> tv = {0, 0, 0, 0.5, 1, 1, 1};
    Poles poles(nu * nv, 3);
    Eigen::VectorXd w(nu * nv);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double a = 2 * M_PI * i / nu;
            poles.row(i * nv + j) << (3 + 0.3 * j) * std::cos(a), (3 + 0.2 * std::sin(2 * a)) * std::sin(a), j;
            w[i * nv + j] = 1.0 + 0.25 * ((i + j) % 3);
        }
    return BSplineSurface(SplineDirection(tu, p, nu, true), SplineDirection(tv, 2, nv, false), poles, w);
}

// Greville abscissae of a whole knot vector.
std::vector<double> grevilles(const std::vector<double>& t, int degree, int n) {
    std::vector<double> g(size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
        for (int k = 1; k <= degree; ++k) g[size_t(i)] += t[size_t(i + k)];
        g[size_t(i)] /= degree;
    }
    return g;
}

// The blend nets (boundary_errors.hpp; unit weights).  Clamped cubic x quadratic net with poles (xi_i, eta_j, xi_i eta_j): by linear
// precision it is exactly S(u, v) = (u, v, u v).
BSplineSurface bilinear_net() {
    const std::vector<double> tu{0, 0, 0, 0, 0.4, 1.1, 2, 2, 2, 2}, tv{-1, -1, -1, 0.5, 1, 1, 1};
    const int nu = 6, nv = 4;
    const std::vector<double> gu = grevilles(tu, 3, nu), gv = grevilles(tv, 2, nv);
    Poles p(nu * nv, 3);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) p.row(i * nv + j) << gu[size_t(i)], gv[size_t(j)], gu[size_t(i)] * gv[size_t(j)];
    return BSplineSurface(SplineDirection(tu, 3, nu, false), SplineDirection(tv, 2, nv, false), p,
                          Eigen::VectorXd::Ones(nu * nv), BSplineSurface::Sums::SpanRelative);
}

// Periodic quintic in u (7 poles, uneven flat knots) x clamped quartic in v.
BSplineSurface periodic_net(BSplineSurface::Sums sums = BSplineSurface::Sums::SpanRelative) {
    const std::vector<double> tu{0.0, 0.7, 1.5, 2.0, 3.1, 3.9, 4.4, 5.0};
    const std::vector<double> tv{0, 0, 0, 0, 0, 1, 1, 1, 1, 1};
    const int nu = 7, nv = 5;
    Poles p(nu * nv, 3);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double a = 2 * M_PI * i / nu;
            p.row(i * nv + j) << (10 + j) * std::cos(a), (10 + j) * std::sin(a), 3.0 * j * j + std::sin(3.0 * i);
        }
    return BSplineSurface(SplineDirection(tu, 5, nu, true), SplineDirection(tv, 4, nv, false), p,
                          Eigen::VectorXd::Ones(nu * nv), sums);
}

void expect_close(const Vector3d& a, const Vector3d& b, double tol) { EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose(); }

void expect_blend_differences(const BSplineSurface& s, double u, double v) {
    const double h = 1e-5;
    const SurfaceDerivatives d = s.derivatives(u, v);
    const SurfaceDerivatives up = s.derivatives(u + h, v), um = s.derivatives(u - h, v);
    const SurfaceDerivatives vp = s.derivatives(u, v + h), vm = s.derivatives(u, v - h);
    const double tol = 1e-6 * (1 + d.s.norm());
    expect_close(d.su, (up.s - um.s) / (2 * h), tol);
    expect_close(d.sv, (vp.s - vm.s) / (2 * h), tol);
    expect_close(d.suu, (up.su - um.su) / (2 * h), tol);
    expect_close(d.suv, (vp.su - vm.su) / (2 * h), tol);
    expect_close(d.suv, (up.sv - um.sv) / (2 * h), tol);
    expect_close(d.svv, (vp.sv - vm.sv) / (2 * h), tol);
}

void expect_derivatives_match_differences(const BSplineSurface& s, double u, double v, double tol) {
    const double h = 1e-5;
    const SurfaceDerivatives d = s.derivatives(u, v);
    const SurfaceDerivatives up = s.derivatives(u + h, v), um = s.derivatives(u - h, v);
    const SurfaceDerivatives vp = s.derivatives(u, v + h), vm = s.derivatives(u, v - h);
    EXPECT_LT((d.su - (up.s - um.s) / (2 * h)).norm(), tol) << u << " " << v;
    EXPECT_LT((d.sv - (vp.s - vm.s) / (2 * h)).norm(), tol) << u << " " << v;
    EXPECT_LT((d.suu - (up.su - um.su) / (2 * h)).norm(), tol) << u << " " << v;
    EXPECT_LT((d.suv - (vp.su - vm.su) / (2 * h)).norm(), tol) << u << " " << v;
    EXPECT_LT((d.suv - (up.sv - um.sv) / (2 * h)).norm(), tol) << u << " " << v;
    EXPECT_LT((d.svv - (vp.sv - vm.sv) / (2 * h)).norm(), tol) << u << " " << v;
}

}  // namespace

TEST(BSplineSurface, DerivativesAgainstDifferences) {
    // off the knots (differences straddle no knot of lower continuity than C2)
    for (bool rational : {false, true}) {
        const BSplineSurface low = greville_surface(3, 4, 2, 1, 0.2, rational);
        const BSplineSurface high = greville_surface(11, 7, 2, 1, 0.2, rational);
        for (double u : {0.05, 0.33, 0.71, 0.93})
            for (double v : {0.08, 0.46, 0.87}) {
                expect_derivatives_match_differences(low, u, v, 1e-5);
                expect_derivatives_match_differences(high, u, v, 1e-4);
            }
    }
    const BSplineSurface ring = periodic_surface();
    for (double u : {-0.77, 0.05, 0.43, 0.97, 1.6})
        for (double v : {0.2, 0.7}) expect_derivatives_match_differences(ring, u, v, 1e-5);
}

TEST(BSplineSurface, PeriodicWrapsAndOrdersAgree) {
    const BSplineSurface ring = periodic_surface();
    for (double u : {0.1, 0.43, 0.8}) {
        const SurfaceDerivatives a = ring.derivatives(u, 0.3), b = ring.derivatives(u + 2.0, 0.3);
        EXPECT_LT((a.s - b.s).norm(), 1e-12);
        EXPECT_LT((a.suu - b.suu).norm(), 1e-9);
        SurfaceDerivatives low;
        ring.evaluate(u, 0.3, 0, low);
        EXPECT_LT((low.s - a.s).norm(), 1e-15);
        ring.evaluate(u, 0.3, 1, low);
        EXPECT_LT((low.su - a.su).norm(), 1e-13);
    }
    // the closing seam joins C2: one period's two ends agree to second order
    const SurfaceDerivatives a = ring.derivatives(1e-12, 0.6), b = ring.derivatives(1.0 - 1e-12, 0.6);
    EXPECT_LT((a.s - b.s).norm(), 1e-9);
    EXPECT_LT((a.suu - b.suu).norm(), 1e-6);
}

TEST(BSplineSurface, GrevillePolesReproduceTheBilinearSurface) {
    // degree 11 x 7 with interior knots (the lower-degree recursion) and 3 x 2
    // (the core's KnotVector): S = (u, v, 0.7 u v), inside and beyond the domain
    for (auto degrees : {std::pair<int, int>{11, 7}, std::pair<int, int>{3, 2}}) {
        const BSplineSurface s = greville_surface(degrees.first, degrees.second, 3, 2, 0.0, false);
        for (double u : {-0.1, 0.0, 0.2, 0.5, 0.77, 1.0, 1.05})
            for (double v : {-0.05, 0.0, 0.31, 0.64, 1.0}) {
                const SurfaceDerivatives d = s.derivatives(u, v);
                EXPECT_LT((d.s - Vector3d(u, v, 0.7 * u * v)).norm(), 1e-12) << u << " " << v;
                EXPECT_LT((d.su - Vector3d(1, 0, 0.7 * v)).norm(), 1e-11);
                EXPECT_LT((d.sv - Vector3d(0, 1, 0.7 * u)).norm(), 1e-11);
                EXPECT_LT(d.suu.norm(), 1e-9);
                EXPECT_LT((d.suv - Vector3d(0, 0, 0.7)).norm(), 1e-9);
                EXPECT_LT(d.svv.norm(), 1e-9);
            }
    }
}

TEST(BSplineSurface, RationalQuarterCircleIsRound) {
    // u: quadratic rational quarter circle of radius 2; v: a straight line
    const double c = std::sqrt(0.5);
    Poles poles(3 * 2, 3);
    poles << 2, 0, 0, 2, 0, 1, 2, 2, 0, 2, 2, 1, 0, 2, 0, 0, 2, 1;
    Eigen::VectorXd w(6);
    w << 1, 1, c, c, 1, 1;
    const BSplineSurface s(SplineDirection({0, 0, 0, 1, 1, 1}, 2, 3, false),
                           SplineDirection({0, 0, 1, 1}, 1, 2, false), poles, w);
    EXPECT_TRUE(s.rational());
    for (double u = 0.0; u <= 1.0; u += 0.125) {
        const SurfaceDerivatives d = s.derivatives(u, 0.4);
        const Eigen::Vector2d p = d.s.head<2>();
        EXPECT_NEAR(p.norm(), 2.0, 1e-14);
        EXPECT_NEAR(d.s.z(), 0.4, 1e-15);
        // the circle's tangent is normal to the radius; its curvature is 1 / 2
        EXPECT_NEAR(p.dot(d.su.head<2>()), 0.0, 1e-13);
        const double speed = d.su.head<2>().norm();
        const double kappa = std::abs(d.su.x() * d.suu.y() - d.su.y() * d.suu.x()) / std::pow(speed, 3);
        EXPECT_NEAR(kappa, 0.5, 1e-12);
    }
}

TEST(BSplineSurface, BadInputIsRejected) {
    const std::vector<double> t = {0, 0, 0, 0, 1, 1, 1, 1};
    Poles poles = Poles::Ones(16, 3);
    Eigen::VectorXd w = Eigen::VectorXd::Ones(16);
    EXPECT_NO_THROW(BSplineSurface(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), poles, w));
    EXPECT_THROW(BSplineSurface(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), Poles::Ones(15, 3),
                                Eigen::VectorXd::Ones(15)),
                 InvalidArgument);
    Eigen::VectorXd bad = w;
    bad[3] = 0.0;
    EXPECT_THROW(BSplineSurface(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), poles, bad),
                 InvalidArgument);
    Poles nan = poles;
    nan(2, 1) = std::nan("");
    EXPECT_THROW(BSplineSurface(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), nan, w),
                 InvalidArgument);
    // degree 26, a periodic direction of degree 7, knots that go back, an empty domain
    EXPECT_THROW(SplineDirection(std::vector<double>(54, 0.0), 26, 27, false), InvalidArgument);
    EXPECT_THROW(SplineDirection({0, 0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 0.97, 1.0}, 7, 8, true), InvalidArgument);
    EXPECT_THROW(SplineDirection({0, 0, 0, 0, 0, 0, 0, 0.5, 0.4, 1, 1, 1, 1, 1, 1, 1}, 6, 9, false), InvalidArgument);
    EXPECT_THROW(SplineDirection(std::vector<double>(16, 0.0), 7, 8, false), InvalidArgument);
    const BSplineSurface s(SplineDirection(t, 3, 4, false), SplineDirection(t, 3, 4, false), poles, w);
    SurfaceDerivatives d;
    EXPECT_THROW(s.evaluate(std::nan(""), 0.5, 2, d), InvalidArgument);
    EXPECT_THROW(s.evaluate(0.5, 0.5, 3, d), InvalidArgument);
}

TEST(BSplineSurface, BlendNetReproducesBilinearPolynomial) {
    const BSplineSurface s = bilinear_net();
    for (double u : {0.0, 0.3, 0.4, 1.7, 2.0})
        for (double v : {-1.0, -0.2, 0.5, 1.0}) {
            const SurfaceDerivatives d = s.derivatives(u, v);
            expect_close(d.s, Vector3d(u, v, u * v), 1e-13);
            expect_close(d.su, Vector3d(1, 0, v), 1e-13);
            expect_close(d.sv, Vector3d(0, 1, u), 1e-13);
            expect_close(d.suu, Vector3d::Zero(), 1e-12);
            expect_close(d.suv, Vector3d(0, 0, 1), 1e-12);
            expect_close(d.svv, Vector3d::Zero(), 1e-12);
        }
}

TEST(BSplineSurface, BlendNetDerivativesAgainstDifferences) {
    const BSplineSurface open = bilinear_net(), closed = periodic_net();
    for (double u : {0.25, 0.9, 1.6})
        for (double v : {-0.6, 0.1, 0.8}) expect_blend_differences(open, u, v);
    for (double u : {-0.3, 0.2, 2.6, 4.8, 7.2})
        for (double v : {0.1, 0.5, 0.9}) expect_blend_differences(closed, u, v);
}

TEST(BSplineSurface, BlendNetPeriodicQuinticInU) {
    const BSplineSurface s = periodic_net();
    for (double u : {0.2, 1.9, 4.1}) {
        const SurfaceDerivatives a = s.derivatives(u, 0.3), b = s.derivatives(u + 5.0, 0.3);
        expect_close(a.s, b.s, 1e-12);
        expect_close(a.suu, b.suu, 1e-10);
    }
}

TEST(BSplineSurface, BlendNetOfWrongSizeIsRejected) {
    const std::vector<double> t{0, 0, 1, 1};
    EXPECT_THROW(BSplineSurface(SplineDirection(t, 1, 2, false), SplineDirection(t, 1, 2, false), Poles::Zero(3, 3),
                                Eigen::VectorXd::Ones(3)),
                 InvalidArgument);
}

TEST(BSplineSurface, BothSumsAreTheSameSurface) {
    // span-relative sums (the blend nets) against OpenCASCADE's, open and
    // periodic, polynomial and rational: the same values to round-off
    const BSplineSurface net = periodic_net();
    const BSplineSurface rational = greville_surface(5, 3, 4, 2, 0.3, true);
    for (double u : {-0.3, 0.2, 0.4, 2.6, 4.8})
        for (double v : {0.0, 0.35, 1.0}) {
            const SurfaceDerivatives a = net.derivatives(u, v);
            // the same net summed as OpenCASCADE does
            const SurfaceDerivatives b = periodic_net(BSplineSurface::Sums::AsOpenCascade).derivatives(u, v);
            EXPECT_LT((a.s - b.s).norm(), 1e-12);
            EXPECT_LT((a.su - b.su).norm(), 1e-11);
            EXPECT_LT((a.suu - b.suu).norm(), 1e-9);
            EXPECT_LT((a.svv - b.svv).norm(), 1e-9);
        }
    const BSplineSurface relative = greville_surface(5, 3, 4, 2, 0.3, true, BSplineSurface::Sums::SpanRelative);
    for (double u : {0.1, 0.45, 0.9})
        for (double v : {0.2, 0.8}) {
            const SurfaceDerivatives a = rational.derivatives(u, v), b = relative.derivatives(u, v);
            EXPECT_LT((a.s - b.s).norm(), 1e-13);
            EXPECT_LT((a.su - b.su).norm(), 1e-11);
            EXPECT_LT((a.suv - b.suv).norm(), 1e-9);
        }
}
