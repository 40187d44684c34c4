// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/assembled_operator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <omp.h>

namespace dnurbs {

// Below this many control points a product is too short to share between threads.
static constexpr int kParallelPoints = 512;

namespace {

// Elements in runs of neighbours (consecutive in the patch's order, about
// √n long: an element row of a square patch), runs coloured greedily by
// shared control points. Runs of one colour write disjoint pairs and go to
// threads whole; within a run consecutive elements share most of their
// pairs, which are then still in cache (single elements coloured apart
// would sweep the whole pattern once per colour).
std::vector<std::vector<std::vector<int>>> colour_runs(const std::vector<const std::vector<int>*>& cps, int ncp) {
    const int ne = int(cps.size());
    const int len = std::max(1, int(std::lround(std::sqrt(double(ne)))));
    std::vector<std::vector<int>> runs;
    for (int e = 0; e < ne; e += len) {
        runs.emplace_back();
        for (int f = e; f < std::min(ne, e + len); ++f) runs.back().push_back(f);
    }
    std::vector<std::vector<int>> of_point(static_cast<size_t>(ncp));
    for (size_t r = 0; r < runs.size(); ++r)
        for (int e : runs[r])
            for (int i : *cps[size_t(e)])
                if (of_point[size_t(i)].empty() || of_point[size_t(i)].back() != int(r)) of_point[size_t(i)].push_back(int(r));
    std::vector<int> colour(runs.size(), -1);
    std::vector<std::vector<std::vector<int>>> groups;
    std::vector<char> taken;
    for (size_t r = 0; r < runs.size(); ++r) {
        taken.assign(groups.size() + 1, 0);
        for (int e : runs[r])
            for (int i : *cps[size_t(e)])
                for (int q : of_point[size_t(i)])
                    if (colour[size_t(q)] >= 0) taken[size_t(colour[size_t(q)])] = 1;
        int c = 0;
        while (taken[size_t(c)]) ++c;
        colour[r] = c;
        if (c == int(groups.size())) groups.emplace_back();
        groups[size_t(c)].push_back(std::move(runs[r]));
    }
    return groups;
}

}  // namespace

PairPattern::PairPattern(const std::vector<const std::vector<int>*>& cps, int n) : ncp(n) {
    std::vector<std::vector<int>> cols(static_cast<size_t>(ncp));
    for (const std::vector<int>* c : cps)
        for (int i : *c)
            for (int j : *c)
                if (i <= j) cols[size_t(i)].push_back(j);
    row_ptr.assign(size_t(ncp) + 1, 0);
    diag.assign(size_t(ncp), -1);
    for (int i = 0; i < ncp; ++i) {
        std::vector<int>& r = cols[size_t(i)];
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
        for (int j : r) {
            if (j == i) diag[size_t(i)] = int(col.size());
            col.push_back(j);
        }
        row_ptr[size_t(i) + 1] = int(col.size());
    }
    slot.assign(cps.size(), {});
    for (size_t e = 0; e < cps.size(); ++e) {
        const std::vector<int>& c = *cps[e];
        const int nl = int(c.size());
        std::vector<int>& s = slot[e];
        s.resize(size_t(nl) * size_t(nl));
        for (int a = 0; a < nl; ++a) {
            const int* first = col.data() + row_ptr[size_t(c[size_t(a)])];
            const int* last = col.data() + row_ptr[size_t(c[size_t(a)]) + 1];
            for (int b = 0; b < nl; ++b)
                s[size_t(a * nl + b)] = c[size_t(a)] > c[size_t(b)]
                                            ? -1  // held by the transposed pair
                                            : int(std::lower_bound(first, last, c[size_t(b)]) - col.data());
        }
    }
    colours = colour_runs(cps, ncp);
}

AssembledOperator::AssembledOperator(std::shared_ptr<const PairPattern> pattern, bool weights)
    : pattern_(std::move(pattern)), stride_(weights ? kStrideWeights : 1), weights_(weights) {
    values_.assign(size_t(pattern_->pairs()) * size_t(stride_), 0.0);
}

void AssembledOperator::add_element(int e, const Blocks* const* terms, const double* coeffs, int count) {
    const std::vector<int>& s = pattern_->slot[size_t(e)];
    double* v = values_.data();
    for (int t = 0; t < count; ++t) {
        const Blocks& B = *terms[t];
        const double c = coeffs[t];
        const int n = int(B.S.rows());
        const bool w = weights_ && B.has_weights();
        // S and Q are symmetric: read them down columns (contiguous).
        for (int a = 0; a < n; ++a) {
            const int* sa = s.data() + size_t(a) * size_t(n);
            const double* Sa = B.S.data() + size_t(a) * size_t(n);
            if (!w) {
                for (int b = 0; b < n; ++b)
                    if (sa[b] >= 0) v[sa[b]] += c * Sa[b];
                continue;
            }
            const double* Qa = B.Q.data() + size_t(a) * size_t(n);
            const double* Pa[3] = {B.P[0].data() + size_t(a) * size_t(n), B.P[1].data() + size_t(a) * size_t(n),
                                   B.P[2].data() + size_t(a) * size_t(n)};
            for (int b = 0; b < n; ++b) {
                if (sa[b] < 0) continue;
                double* z = v + kStrideWeights * size_t(sa[b]);
                z[0] += c * Sa[b];
                for (int x = 0; x < 3; ++x) {
                    z[1 + x] += c * B.P[x](a, b);
                    z[4 + x] += c * Pa[x][b];
                }
                z[7] += c * Qa[b];
            }
        }
    }
}

void AssembledOperator::combine(const AssembledOperator* const* ops, const double* coeffs, int count) {
    const int n = int(values_.size());
    double* v = values_.data();
#pragma omp parallel for schedule(static) num_threads(threads_) if (n > 100000 && threads_ > 1)
    for (int k = 0; k < n; ++k) {
        double acc = 0.0;
        for (int t = 0; t < count; ++t) acc += coeffs[t] * ops[t]->values_[size_t(k)];
        v[k] = acc;
    }
}

// Only pairs i <= j are stored: a pair adds its block to row i and, off the
// diagonal, its transpose to row j. Threads take contiguous rows; a
// transposed block for a row past a thread's own goes to that thread's
// buffer (a band of rows beyond its last), summed in afterwards.
void AssembledOperator::apply(const Eigen::VectorXd& x, Eigen::VectorXd& y, int offset, double scale) const {
    if (scale == 0.0) return;
    const PairPattern& pat = *pattern_;
    const double* xs = x.data() + offset;
    double* ys = y.data() + offset;
    const int nthreads = pat.ncp > kParallelPoints && threads_ > 1 ? threads_ : 1;
    if (nthreads == 1) {
        apply_rows(xs, ys, nullptr, 0, pat.ncp, scale);
        return;
    }
    if (spill_.size() != size_t(nthreads)) spill_.assign(size_t(nthreads), std::vector<double>());
    std::vector<int> first(size_t(nthreads) + 1), last(size_t(nthreads), 0);
    for (int t = 0; t <= nthreads; ++t) first[size_t(t)] = int(int64_t(pat.ncp) * t / nthreads);
#pragma omp parallel num_threads(nthreads)
    {
        const int t = omp_get_thread_num();
        const int r0 = first[size_t(t)], r1 = first[size_t(t) + 1];
        int top = r1;  // one past the last row this thread's pairs reach
        for (int i = r0; i < r1; ++i)
            if (pat.row_ptr[size_t(i) + 1] > pat.row_ptr[size_t(i)])
                top = std::max(top, pat.col[size_t(pat.row_ptr[size_t(i) + 1] - 1)] + 1);
        last[size_t(t)] = top;
        std::vector<double>& own = spill_[size_t(t)];
        if (own.size() != 4 * size_t(pat.ncp)) own.assign(4 * size_t(pat.ncp), 0.0);
        std::fill(own.begin() + 4 * r1, own.begin() + 4 * top, 0.0);
        apply_rows(xs, ys, own.data(), r0, r1, scale);
#pragma omp barrier
#pragma omp single
        for (int u = 0; u < nthreads; ++u)
            for (int k = 4 * first[size_t(u) + 1]; k < 4 * last[size_t(u)]; ++k) ys[k] += spill_[size_t(u)][size_t(k)];
    }
}

// Rows r0 .. r1 - 1 of y += scale A x; transposed blocks for rows from r1
// on go to spill (indexed like y), or to y when spill is null.
void AssembledOperator::apply_rows(const double* xs, double* y, double* spill, int r0, int r1, double scale) const {
    const PairPattern& pat = *pattern_;
    const double* v = values_.data();
    const int* col = pat.col.data();
    using V4 = Eigen::Array4d;
    auto target = [&](int j) { return spill && j >= r1 ? spill + 4 * j : y + 4 * j; };
    for (int i = r0; i < r1; ++i) {
        const int begin = pat.row_ptr[size_t(i)], end = pat.row_ptr[size_t(i) + 1];
        const Eigen::Map<const V4> xi(xs + 4 * i);
        if (weights_) {
            // z = [S, A, B, Q] with A_x = (i_x, j_w), B_x = (i_w, j_x). Row i:
            // positions S x_j + x_jw A (lanes 0-2 of a1 + a2), weight
            // B·x_j + Q x_jw (the lane sum of a3). Row j (j > i): positions
            // S x_i + x_iw B, weight A·x_i + Q x_iw.
            V4 a1 = V4::Zero(), a2 = V4::Zero(), a3 = V4::Zero();
            for (int k = begin; k < end; ++k) {
                const int j = col[k];
                const double* z = v + kStrideWeights * size_t(k);
                const Eigen::Map<const V4> xj(xs + 4 * j);
                const Eigen::Map<const V4> A(z + 1), B(z + 4);  // lane 3 of A is B_0: unused
                a1 += z[0] * xj;
                a2 += xj[3] * A;
                a3 += B * xj;  // lane 3: Q x_jw
                if (j == i) continue;
                V4 t = scale * (z[0] * xi + xi[3] * B);
                const V4 wv = A * xi;
                t[3] = scale * (wv[0] + wv[1] + wv[2] + z[7] * xi[3]);
                Eigen::Map<V4>(target(j)) += t;
            }
            const V4 pos = a1 + a2;
            y[4 * i] += scale * pos[0], y[4 * i + 1] += scale * pos[1], y[4 * i + 2] += scale * pos[2];
            y[4 * i + 3] += scale * a3.sum();
        } else {
            // Positions only: the weight rows stay untouched (frozen).
            V4 acc = V4::Zero();
            for (int k = begin; k < end; ++k) {
                const int j = col[k];
                acc += v[k] * Eigen::Map<const V4>(xs + 4 * j);
                if (j == i) continue;
                double* yj = target(j);
                const double c = scale * v[k];
                yj[0] += c * xi[0], yj[1] += c * xi[1], yj[2] += c * xi[2];
            }
            y[4 * i] += scale * acc[0], y[4 * i + 1] += scale * acc[1], y[4 * i + 2] += scale * acc[2];
        }
    }
}

void AssembledOperator::triplets(int offset, double c, std::vector<Eigen::Triplet<double>>& out) const {
    const PairPattern& pat = *pattern_;
    for (int i = 0; i < pat.ncp; ++i)
        for (int k = pat.row_ptr[size_t(i)]; k < pat.row_ptr[size_t(i) + 1]; ++k) {
            const int gi = offset + 4 * i, gj = offset + 4 * pat.col[size_t(k)];
            const double* z = values_.data() + size_t(stride_) * size_t(k);
            // The pair's block (i, j) and, off the diagonal, its transpose.
            const int blocks = gi == gj ? 1 : 2;
            for (int t = 0; t < blocks; ++t) {
                const int r = t ? gj : gi, q = t ? gi : gj;
                for (int x = 0; x < 3; ++x) out.emplace_back(r + x, q + x, c * z[0]);
                if (!weights_) continue;
                for (int x = 0; x < 3; ++x) {
                    out.emplace_back(r + x, q + 3, c * z[(t ? 4 : 1) + x]);
                    out.emplace_back(r + 3, q + x, c * z[(t ? 1 : 4) + x]);
                }
                out.emplace_back(r + 3, q + 3, c * z[7]);
            }
        }
}

void AssembledOperator::add_diagonal(Eigen::VectorXd& d, int offset) const {
    for (int i = 0; i < pattern_->ncp; ++i) {
        const int k = pattern_->diag[size_t(i)];
        if (k < 0) continue;
        const double* z = values_.data() + size_t(stride_) * size_t(k);
        for (int x = 0; x < 3; ++x) d[offset + 4 * i + x] += z[0];
        if (weights_) d[offset + 4 * i + 3] += z[7];
    }
}

Eigen::Matrix4d AssembledOperator::point_block(int i) const {
    Eigen::Matrix4d B = Eigen::Matrix4d::Zero();
    const int k = pattern_->diag[size_t(i)];
    if (k < 0) return B;
    const double* z = values_.data() + size_t(stride_) * size_t(k);
    for (int x = 0; x < 3; ++x) B(x, x) = z[0];
    if (!weights_) return B;
    for (int x = 0; x < 3; ++x) {
        B(x, 3) = z[1 + x];
        B(3, x) = z[4 + x];
    }
    B(3, 3) = z[7];
    return B;
}

}  // namespace dnurbs
