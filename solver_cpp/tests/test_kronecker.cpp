// SPDX-License-Identifier: GPL-3.0-or-later
// The separable fast path must equal element-by-element products.
#include <gtest/gtest.h>

#include "dnurbs/kronecker.hpp"
#include "test_models.hpp"

using namespace dnurbs;

namespace {

Material material(double mu, double gamma, std::array<double, 3> alpha, std::array<double, 6> beta) {
    Material mat;
    mat.mu = mu;
    mat.gamma = gamma;
    mat.alpha = alpha;
    mat.beta = beta;
    return mat;
}

std::vector<Patch> one_patch(const Model& m, const Material& mat) {
    std::vector<Patch> patches;
    patches.emplace_back(m, mat, std::array<int, 3>{{0, 0, 0}});
    return patches;
}

}  // namespace

TEST(Kronecker, MatchesElementProducts) {
    for (bool periodic : {false, true}) {
        Model m = test::surface(7, 6, 3, 2, periodic, /*separable_weights=*/true);
        std::vector<Patch> patches = one_patch(m, material(1.3, 0.7, {{0.5, 2.0, 0}}, {{0.3, 0.9, 1.7, 0, 0, 0}}));
        ASSERT_TRUE(KroneckerOperator::applicable(patches[0]));
        KroneckerOperator kron(patches[0]);
        Physics dyn(patches, /*frozen=*/false);  // element path, weights columns ignored below
        dyn.update(m.p(), Physics::Loads());
        Eigen::VectorXd x = Eigen::VectorXd::Random(m.ndof());
        for (int i = 3; i < x.size(); i += 4) x[i] = 0;  // frozen weights: no weight motion
        Eigen::VectorXd y1 = Eigen::VectorXd::Zero(m.ndof()), y2;
        kron.apply(0.4, 1.1, 2.5, x, y1);
        dyn.apply(0.4, 1.1, 2.5, x, y2, false);
        for (int i = 0; i < x.size(); ++i)
            if (i % 4 != 3) EXPECT_NEAR(y1[i], y2[i], 1e-11 * (1 + std::abs(y2[i]))) << "periodic " << periodic << " i " << i;
        Eigen::VectorXd d = kron.diagonal(0.4, 1.1, 2.5);
        SparseMatrix A = dyn.assemble(0.4, 1.1, 2.5, false);
        for (int i = 0; i < x.size(); ++i)
            if (i % 4 != 3) EXPECT_NEAR(d[i], A.coeff(i, i), 1e-11 * (1 + std::abs(d[i])));
    }
}

TEST(Kronecker, PairedPointsMatchElementProducts) {
    // Nets wide enough for the paired interior points (and the single ones
    // near the ends); below the two-thread threshold, so threads = 2 runs
    // the one-thread path here (the next test covers two threads).
    for (int nv : {13, 96}) {
        Model m = test::surface(90, nv, 3, 3, false, /*separable_weights=*/true);
        std::vector<Patch> patches = one_patch(m, material(0.8, 0.2, {{0.4, 1.5, 0}}, {{0.6, 0.5, 1.1, 0, 0, 0}}));
        ASSERT_TRUE(KroneckerOperator::applicable(patches[0]));
        Physics dyn(patches, /*frozen=*/false);
        dyn.update(m.p(), Physics::Loads());
        Eigen::VectorXd x = Eigen::VectorXd::Random(m.ndof());
        for (int i = 3; i < x.size(); i += 4) x[i] = 0;
        Eigen::VectorXd ref;
        dyn.apply(0.4, 1.1, 2.5, x, ref, false);
        for (int threads : {1, 2}) {
            KroneckerOperator kron(patches[0]);
            kron.set_threads(threads);
            Eigen::VectorXd y;
            kron.apply(0.4, 1.1, 2.5, x, y);
            ASSERT_EQ(y.size(), ref.size());
            for (int i = 0; i < x.size(); ++i)
                if (i % 4 != 3) ASSERT_NEAR(y[i], ref[i], 1e-11 * (1 + std::abs(ref[i]))) << "nv " << nv << " threads " << threads << " i " << i;
        }
    }
}

TEST(Kronecker, TwoThreadsMatchOneOnALargeNet) {
    // Above the two-thread threshold (65536 points).
    Model m = test::surface(260, 256, 3, 3, false, /*separable_weights=*/true);
    std::vector<Patch> patches = one_patch(m, Material());
    ASSERT_TRUE(KroneckerOperator::applicable(patches[0]));
    Eigen::VectorXd x = Eigen::VectorXd::Random(m.ndof());
    Eigen::VectorXd y[2];
    for (int t = 0; t < 2; ++t) {
        KroneckerOperator kron(patches[0]);
        kron.set_threads(t + 1);
        kron.apply(0.4, 1.1, 2.5, x, y[t]);
    }
    EXPECT_LE((y[1] - y[0]).cwiseAbs().maxCoeff(), 1e-13 * (1 + y[0].cwiseAbs().maxCoeff()));
}
