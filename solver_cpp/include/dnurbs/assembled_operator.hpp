// SPDX-License-Identifier: GPL-3.0-or-later
// Global matrices of one patch (M, D, K of eqs. 12, 14, 16 or a combination
// a M + b D + c K) assembled into a control-point sparse pattern, in the
// structured form of element_matrices.hpp. Element-by-element products touch
// every control-point pair once per element holding both (up to (p+1)^dim
// times); the assembled matrix touches it once, and conjugate gradients
// takes many products per assembly (§6.3).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "dnurbs/element_matrices.hpp"

namespace dnurbs {

// The pairs of control points that share an element, and where each
// element's local pairs land in it.
struct PairPattern {
    // cps[e]: element e's control points (patch-local indices).
    PairPattern(const std::vector<const std::vector<int>*>& cps, int ncp);
    int ncp = 0;
    // CSR over control points, pairs i <= j only (the matrices are symmetric);
    // diag[i]: pair (i, i) or -1.
    std::vector<int> row_ptr, col, diag;
    // [element] (nloc * nloc) pair index of local (a, b), a * nloc + b; -1 where
    // the pair is stored as (b, a).
    std::vector<std::vector<int>> slot;
    // colour -> runs -> elements: runs of one colour share no point; a run is
    // assembled in order by one thread.
    std::vector<std::vector<std::vector<int>>> colours;
    int elements() const { return int(slot.size()); }
    int pairs() const { return int(col.size()); }
};

class AssembledOperator {
public:
    AssembledOperator() = default;
    // weights: the position-weight blocks P and weight blocks Q exist.
    AssembledOperator(std::shared_ptr<const PairPattern> pattern, bool weights);
    bool empty() const { return !pattern_; }
    void set_threads(int n) { threads_ = n < 1 ? 1 : n; }

    // this = Σ_t coeffs[t] terms[t] over elements; terms_of(e, terms, coeffs)
    // fills element e's terms (at most 6) and returns their count.
    template <class TermsOf> void assemble(TermsOf&& terms_of);
    // Element by element: zero(), then add(e, X, c) for the elements in
    // any order, concurrently only for elements of one colour.
    void zero() { std::fill(values_.begin(), values_.end(), 0.0); }
    void add(int e, const Blocks& X, double c) {
        const Blocks* t = &X;
        add_element(e, &t, &c, 1);
    }
    // Triplets of c x this at global index offset (rows/columns 4i + r).
    void triplets(int offset, double c, std::vector<Eigen::Triplet<double>>& out) const;
    // this = Σ_t coeffs[t] ops[t] (same pattern).
    void combine(const AssembledOperator* const* ops, const double* coeffs, int count);

    // y[offset + 4 i + r] += scale (A x)[offset + 4 i + r]; x, y global (ndof).
    void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y, int offset, double scale = 1.0) const;
    void add_diagonal(Eigen::VectorXd& d, int offset) const;
    // 4x4 diagonal block [x y z w] of control point i.
    Eigen::Matrix4d point_block(int i) const;

private:
    // Per pair (i, j), i <= j, `stride_` values: S(i,j), then with weights
    // P[x](i,j) (position x of i, weight of j), P[x](j,i), Q(i,j).
    static constexpr int kStrideWeights = 8;
    void add_element(int e, const Blocks* const* terms, const double* coeffs, int count);
    void apply_rows(const double* x, double* y, double* spill, int r0, int r1, double scale) const;

    std::shared_ptr<const PairPattern> pattern_;
    int stride_ = 1, threads_ = 1;
    bool weights_ = false;
    // (pairs * stride_); 64-byte aligned so that a pair's 8 values are one cache line.
    std::vector<double, Eigen::aligned_allocator<double>> values_;
    mutable std::vector<std::vector<double>> spill_;  // per thread (4 ncp): blocks for rows past its own
};

template <class TermsOf>
void AssembledOperator::assemble(TermsOf&& terms_of) {
    std::fill(values_.begin(), values_.end(), 0.0);
    for (const std::vector<std::vector<int>>& runs : pattern_->colours) {
        const int n = int(runs.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) if (n > 1 && threads_ > 1)
        for (int g = 0; g < n; ++g)
            for (int e : runs[size_t(g)]) {
                const Blocks* terms[6];
                double coeffs[6];
                const int count = terms_of(e, terms, coeffs);
                add_element(e, terms, coeffs, count);
            }
    }
}

}  // namespace dnurbs
