// SPDX-License-Identifier: GPL-3.0-or-later
// Frozen, separable weights (w_ij = a_i b_j) and uniform densities: the
// surface matrices are sums of Kronecker products of banded 1-D matrices
// (docs: shared/notes/performance.md),
//   M = μ Mu⊗Mv,  K = α11 K1u⊗Mv + α22 Mu⊗K1v + β11 K2u⊗Mv + β12 K1u⊗K1v + β22 Mu⊗K2v,
// applied as Y = Σ A X Bᵀ on the (nu, nv) arrays of each coordinate.
#pragma once
#include <Eigen/Sparse>
#include <vector>

#include "dnurbs/physics.hpp"

namespace dnurbs {

class KroneckerOperator {
public:
    static bool applicable(const Patch& patch);
    explicit KroneckerOperator(const Patch& patch);
    // y = (a M + b D + c K) x on the position components (weights frozen);
    // y is overwritten (sized here).
    void apply(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
    Eigen::VectorXd diagonal(double a, double b, double c) const;

    void set_threads(int n) { threads_ = n; }

private:
    // A banded 1-D matrix: row i has entries band(i, k) at columns col(i, k).
    struct Banded {
        Eigen::MatrixXd band;   // (n, width)
        Eigen::MatrixXi col;    // (n, width)
        Banded combined(double a, const Banded& B, double b) const;  // a this + b B
        double diag(int i) const;
    };
    struct Direction {
        Banded M, K1, K2;  // ∫ R_i R_j, ∫ R'_i R'_j, ∫ R''_i R''_j
    };
    static Direction build(const Model& model, int d, const Eigen::VectorXd& w1, int nq);
    // The combined 1-D matrices for one (a, b, c), cached: CG applies the
    // same combination many times.
    struct Terms {
        double a = 0, b = 0, c = 0;
        bool valid = false, has_rv = false;
        Banded Lu, Rv;
        double c12 = 0;
        Eigen::VectorXd diag;
        std::vector<int> pair_j, single_j;  // v points applied in pairs (first of each) or alone
        std::vector<double> pair_coef;      // (pairs, width, 3 matrices, 8) band values per pair
    };
    void pair_points(Terms& T) const;
    const Terms& terms(double a, double b, double c) const;
    Direction u_, v_;
    int threads_ = 1;
    mutable std::vector<Terms> cache_;
    mutable std::vector<double> scratch_;
    Material mat_;
    int nu_ = 0, nv_ = 0;
};

}  // namespace dnurbs
