// SPDX-License-Identifier: GPL-3.0-or-later
// B-spline basis: partition of unity, derivatives against finite differences,
// validation of knot vectors, Gauss rules exact to degree 2n - 1.
#include <gtest/gtest.h>

#include <cmath>

#include "dnurbs/basis.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/quadrature.hpp"
#include "test_models.hpp"

using namespace dnurbs;

namespace {

double sum_row(const Eigen::MatrixXd& d, int row) { return d.row(row).sum(); }

Eigen::MatrixXd ders_at(const KnotVector& kv, double u) {
    Eigen::MatrixXd d(3, kv.degree() + 1);
    d.setZero();
    kv.evaluate(kv.find_span(u), kv.wrap(u), std::min(2, kv.degree()), d.topRows(std::min(2, kv.degree()) + 1));
    return d;
}

}  // namespace

TEST(Basis, PartitionOfUnityAndDerivatives) {
    for (int p = 1; p <= 5; ++p)
        for (bool periodic : {false, true}) {
            const int n = 9;
            std::vector<double> k = periodic ? test::periodic_knots(n) : test::open_knots(n, p);
            if (!periodic && p >= 2) k[size_t(p + 2)] = k[size_t(p + 1)];  // a double interior knot
            KnotVector kv(k, p, n, periodic);
            for (double u = 0.013; u < 1.0; u += 0.0731) {
                Eigen::MatrixXd d = ders_at(kv, u);
                EXPECT_NEAR(sum_row(d, 0), 1.0, 1e-14);
                EXPECT_NEAR(sum_row(d, 1), 0.0, 1e-10);
                // First derivative of each function against central differences.
                const double h = 1e-6;
                Eigen::MatrixXd dp = ders_at(kv, u + h), dm = ders_at(kv, u - h);
                if (kv.find_span(u + h) == kv.find_span(u - h))
                    for (int r = 0; r <= p; ++r) EXPECT_NEAR(d(1, r), (dp(0, r) - dm(0, r)) / (2 * h), 1e-6);
            }
        }
}

TEST(Basis, RejectsBadKnotVectors) {
    EXPECT_THROW(KnotVector({0, 0, 0, 1, 1, 1}, 3, 2, false), InvalidArgument);          // too few poles
    EXPECT_THROW(KnotVector({0, 0, 0, 0, 1, 1, 1}, 3, 4, false), InvalidArgument);       // wrong length
    EXPECT_THROW(KnotVector({0, 0, 0, 0, 0.7, 0.5, 1, 1, 1, 1}, 3, 6, false), InvalidArgument);  // decreasing
    EXPECT_THROW(KnotVector({0, 0, 0, 0, .5, .5, .5, .5, 1, 1, 1, 1}, 3, 8, false), InvalidArgument);  // mult 4
    EXPECT_THROW(KnotVector({0, 0, 0, 0, NAN, 1, 1, 1, 1}, 3, 5, false), InvalidArgument);
    EXPECT_THROW(KnotVector({0, 1, 2, 3, 4, 4}, 3, 5, true), InvalidArgument);           // closing knot repeated
    EXPECT_THROW(KnotVector({0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1}, 6, 6, false), InvalidArgument);  // degree 6
}

TEST(Basis, PeriodicWrapAndSpans) {
    KnotVector kv(test::periodic_knots(7), 3, 7, true);
    EXPECT_EQ(kv.spans().size(), 7u);
    for (double u : {0.1, 0.5, 0.9}) {
        Eigen::MatrixXd a = ders_at(kv, u), b = ders_at(kv, u + 1.0), c = ders_at(kv, u - 3.0);
        EXPECT_NEAR((a - b).cwiseAbs().maxCoeff(), 0.0, 1e-12);
        EXPECT_NEAR((a - c).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    }
}

TEST(Quadrature, GaussLegendreExactness) {
    for (int n = 1; n <= 12; ++n) {
        const GaussRule& g = gauss_legendre(n);
        for (int k = 0; k <= 2 * n - 1; ++k) {
            double s = 0;
            for (int i = 0; i < n; ++i) s += g.w[size_t(i)] * std::pow(g.x[size_t(i)], k);
            EXPECT_NEAR(s, 1.0 / (k + 1), 1e-14) << "n " << n << " k " << k;
        }
    }
    EXPECT_THROW(gauss_legendre(0), InvalidArgument);
}
