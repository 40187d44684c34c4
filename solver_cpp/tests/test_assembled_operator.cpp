// SPDX-License-Identifier: GPL-3.0-or-later
// The assembled products (pairs i <= j, transposed blocks added in the
// product, rows shared between threads) must equal the assembled sparse
// matrix, on one thread and on two.
#include <gtest/gtest.h>

#include "dnurbs/physics.hpp"
#include "test_models.hpp"

using namespace dnurbs;

namespace {

Material material() {
    Material mat;
    mat.mu = 1.3;
    mat.gamma = 0.7;
    mat.alpha = {{0.5, 2.0, 0}};
    mat.beta = {{0.3, 0.9, 1.7, 0, 0, 0}};
    return mat;
}

// y = (a M + b D + c K) x by the physics on `threads` threads.
Eigen::VectorXd product(std::vector<Patch>& patches, bool frozen, int threads, const Eigen::VectorXd& x) {
    Physics phys(patches, frozen);
    phys.set_threads(threads);
    phys.update(patches[0].model.p(), Physics::Loads());
    Eigen::VectorXd y;
    phys.apply(0.4, 1.1, 2.5, x, y, false);
    return y;
}

}  // namespace

TEST(AssembledOperator, ProductEqualsSparseMatrixOnOneAndTwoThreads) {
    // 26 x 24 control points: above the threshold where products use two threads.
    for (bool periodic : {false, true}) {
        Model m = test::surface(26, 24, 3, 3, periodic, /*separable_weights=*/false);
        std::vector<Patch> patches;
        patches.emplace_back(m, material(), std::array<int, 3>{{0, 0, 0}});
        Physics phys(patches, /*frozen=*/false);
        phys.update(m.p(), Physics::Loads());
        const SparseMatrix A = phys.assemble(0.4, 1.1, 2.5, false);
        const Eigen::VectorXd x = Eigen::VectorXd::Random(m.ndof());
        const Eigen::VectorXd ref = A * x;
        const double scale = ref.cwiseAbs().maxCoeff();
        for (int threads : {1, 2}) {
            const Eigen::VectorXd y = product(patches, false, threads, x);
            ASSERT_EQ(y.size(), ref.size());
            EXPECT_LE((y - ref).cwiseAbs().maxCoeff(), 1e-12 * scale) << "periodic " << periodic << " threads " << threads;
        }
        // The assembled matrix is symmetric (both triangles come from the pairs i <= j).
        EXPECT_LE((SparseMatrix(A.transpose()) - A).cwiseAbs().sum(), 1e-12 * A.cwiseAbs().sum());
    }
}
