// SPDX-License-Identifier: GPL-3.0-or-later
// Weighted Gram sums C(i, j) += Σ_t c_t a_t[i] b_t[j] of short columns, the
// inner loop of the element matrices (eqs. 12, 14, 16): with the column
// length N known at compile time the sums stay in vector registers and the
// columns are read where the Jacobian left them (no packing, no copies).
#pragma once
#include <Eigen/Dense>

namespace dnurbs {

// a, b: (T) pointers to columns of N doubles; c: (T) weights;
// C: (N, N) column-major, accumulated.
template <int N>
void weighted_gram(const double* const* a, const double* const* b, const double* c, int T, double* C) {
    using Col = Eigen::Matrix<double, N, 1>;
    constexpr int kCols = N < 8 ? N : 8;  // columns of C held in registers per pass
    Eigen::Map<Eigen::Matrix<double, N, N>> out(C);
    for (int j0 = 0; j0 + kCols <= N; j0 += kCols) {
        Eigen::Matrix<double, N, kCols> acc = Eigen::Matrix<double, N, kCols>::Zero();
        for (int t = 0; t < T; ++t) {
            // The weight goes on a (once per column), b's entries are
            // broadcast from memory into the multiply-adds.
            const Col at = c[t] * Eigen::Map<const Col>(a[t]);
            const double* bt = b[t] + j0;
            for (int jj = 0; jj < kCols; ++jj) acc.col(jj).noalias() += bt[jj] * at;
        }
        out.template middleCols<kCols>(j0) += acc;
    }
    constexpr int kRest = N % kCols;
    if constexpr (kRest > 0) {
        constexpr int j0 = N - kRest;
        Eigen::Matrix<double, N, kRest> acc = Eigen::Matrix<double, N, kRest>::Zero();
        for (int t = 0; t < T; ++t) {
            const Col at = c[t] * Eigen::Map<const Col>(a[t]);
            const double* bt = b[t] + j0;
            for (int jj = 0; jj < kRest; ++jj) acc.col(jj).noalias() += bt[jj] * at;
        }
        out.template middleCols<kRest>(j0) += acc;
    }
}

namespace detail {

// Columns J0 .. J0 + 7 of a symmetric sum, rows J0 .. N - 1 only (the rest
// is the transpose of what the earlier blocks hold).
template <int N, int J0>
void symmetric_gram_block(const double* const* a, const double* c, int T, double* C) {
    constexpr int kCols = N - J0 < 8 ? N - J0 : 8;
    constexpr int kRows = N - J0;
    Eigen::Matrix<double, kRows, kCols> acc = Eigen::Matrix<double, kRows, kCols>::Zero();
    for (int t = 0; t < T; ++t) {
        const Eigen::Matrix<double, kRows, 1> at = c[t] * Eigen::Map<const Eigen::Matrix<double, kRows, 1>>(a[t] + J0);
        const double* bt = a[t] + J0;
        for (int jj = 0; jj < kCols; ++jj) acc.col(jj).noalias() += bt[jj] * at;
    }
    Eigen::Map<Eigen::Matrix<double, N, N>>(C).template block<kRows, kCols>(J0, J0) += acc;
    if constexpr (J0 + kCols < N) symmetric_gram_block<N, J0 + kCols>(a, c, T, C);
}

}  // namespace detail

// C += Σ_t c_t a_t a_tᵀ, lower triangle (and the diagonal blocks) only:
// call symmetrize_from_lower once the sums are complete.
template <int N>
void weighted_gram_lower(const double* const* a, const double* c, int T, double* C) {
    detail::symmetric_gram_block<N, 0>(a, c, T, C);
}

template <int N>
void symmetrize_from_lower(double* C) {
    for (int j = 1; j < N; ++j)
        for (int i = 0; i < j; ++i) C[j * N + i] = C[i * N + j];
}

}  // namespace dnurbs
