// SPDX-License-Identifier: GPL-3.0-or-later
// Weighted Gram sums C(i, j) += Σ_t c_t a_t[i] b_t[j] of short columns, the
// inner loop of the element matrices (eqs. 12, 14, 16): with the column
// length N known at compile time the sums stay in vector registers and the
// columns are read where the Jacobian left them (no packing, no copies).
#pragma once
#include <Eigen/Dense>

namespace dnurbs {

namespace detail {

// C(r0 .., j0 ..) += Σ_t c_t a_t[r0 ..] b_t[j0 ..]ᵀ for one kRows x kCols block
// held in registers: the weight goes on a (once per column), b's entries are
// broadcast from memory into the multiply-adds.
template <int N, int kRows, int kCols>
void gram_block(const double* const* a, const double* const* b, const double* c, int T, int r0, int j0, double* C) {
    using Col = Eigen::Matrix<double, kRows, 1>;
    Eigen::Matrix<double, kRows, kCols> acc = Eigen::Matrix<double, kRows, kCols>::Zero();
    for (int t = 0; t < T; ++t) {
        const Col at = c[t] * Eigen::Map<const Col>(a[t] + r0);
        const double* bt = b[t] + j0;
        for (int jj = 0; jj < kCols; ++jj) acc.col(jj).noalias() += bt[jj] * at;
    }
    Eigen::Map<Eigen::Matrix<double, N, N>>(C).template block<kRows, kCols>(r0, j0) += acc;
}

// Columns J0 .. N - 1, eight at a time; kLower: rows from J0 only (the rest
// of a symmetric sum is the transpose of what the earlier blocks hold).
template <int N, int J0, bool kLower>
void gram_columns(const double* const* a, const double* const* b, const double* c, int T, double* C) {
    constexpr int kCols = N - J0 < 8 ? N - J0 : 8;
    constexpr int kR0 = kLower ? J0 : 0;
    gram_block<N, N - kR0, kCols>(a, b, c, T, kR0, J0, C);
    if constexpr (J0 + kCols < N) gram_columns<N, J0 + kCols, kLower>(a, b, c, T, C);
}

}  // namespace detail

// a, b: (T) pointers to columns of N doubles; c: (T) weights;
// C: (N, N) column-major, accumulated.
template <int N>
void weighted_gram(const double* const* a, const double* const* b, const double* c, int T, double* C) {
    detail::gram_columns<N, 0, false>(a, b, c, T, C);
}

// C += Σ_t c_t a_t a_tᵀ, lower triangle (and the diagonal blocks) only:
// call symmetrize_from_lower once the sums are complete.
template <int N>
void weighted_gram_lower(const double* const* a, const double* c, int T, double* C) {
    detail::gram_columns<N, 0, true>(a, a, c, T, C);
}

template <int N>
void symmetrize_from_lower(double* C) {
    for (int j = 1; j < N; ++j)
        for (int i = 0; i < j; ++i) C[j * N + i] = C[i * N + j];
}

}  // namespace dnurbs
