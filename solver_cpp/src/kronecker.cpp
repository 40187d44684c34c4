// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/kronecker.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"
#include "dnurbs/quadrature.hpp"

namespace dnurbs {
namespace {

// Factor w_ij = a_i b_j if the weights allow it (to round-off).
bool separate(const Model& m, Eigen::VectorXd& a, Eigen::VectorXd& b) {
    const int nu = m.count(0), nv = m.count(1);
    const Eigen::VectorXd& p = m.p();
    auto w = [&](int i, int j) { return p[4 * (i * nv + j) + 3]; };
    a.resize(nu);
    b.resize(nv);
    for (int j = 0; j < nv; ++j) b[j] = w(0, j) / w(0, 0);
    for (int i = 0; i < nu; ++i) a[i] = w(i, 0);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j)
            if (std::abs(a[i] * b[j] - w(i, j)) > 1e-14 * w(i, j)) return false;
    return true;
}

}  // namespace

bool KroneckerOperator::applicable(const Patch& patch) {
    if (patch.model.dim() != 2 || !patch.elements.standard()) return false;
    Eigen::VectorXd a, b;
    return separate(patch.model, a, b);
}

KroneckerOperator::Direction KroneckerOperator::build(const Model& model, int d, const Eigen::VectorXd& w1,
                                                      int nq) {
    const KnotVector& kv = model.basis(d);
    const int n = kv.count();
    Eigen::VectorXd p1 = Eigen::VectorXd::Zero(4 * n);
    for (int i = 0; i < n; ++i) p1[4 * i + 3] = w1[i];
    Model line({kv}, p1);
    const GaussRule& g = gauss_legendre(nq);
    // Dense accumulation: 1-D nets are small (a few hundred poles at most).
    Eigen::MatrixXd Md = Eigen::MatrixXd::Zero(n, n), K1 = Md, K2 = Md;
    LocalJacobian J;
    const auto& ext = kv.extended();
    for (int s : kv.spans()) {
        const double lo = ext[size_t(s)], h = ext[size_t(s + 1)] - lo;
        for (size_t q = 0; q < g.x.size(); ++q) {
            double u = lo + h * g.x[q];
            PointBasis b;
            b.span[0] = s;
            Eigen::MatrixXd ders = Eigen::MatrixXd::Zero(3, kv.degree() + 1);
            kv.evaluate(s, u, std::min(2, kv.degree()), ders.topRows(std::min(2, kv.degree()) + 1));
            b.ders[0].setZero();
            b.ders[0].leftCols(kv.degree() + 1) = ders;
            line.local_jacobian(b, p1, 2, J);
            const double w = h * g.w[q];
            for (int i = 0; i < J.nloc(); ++i)
                for (int j = 0; j < J.nloc(); ++j) {
                    const int a = J.cp[size_t(i)], c = J.cp[size_t(j)];
                    Md(a, c) += w * J.R(i, 0) * J.R(j, 0);
                    K1(a, c) += w * J.R(i, 1) * J.R(j, 1);
                    K2(a, c) += w * J.R(i, 2) * J.R(j, 2);
                }
        }
    }
    // Common sparsity: basis functions i and j overlap.
    const int width = 2 * kv.degree() + 1;
    auto to_band = [&](const Eigen::MatrixXd& A) {
        Banded B;
        B.band.setZero(n, width);
        B.col.setZero(n, width);
        for (int i = 0; i < n; ++i)
            for (int k = 0; k < width; ++k) {
                int j = i - kv.degree() + k;
                j = ((j % n) + n) % n;
                if (!kv.periodic() && (i - kv.degree() + k < 0 || i - kv.degree() + k >= n)) {
                    B.col(i, k) = i;  // padding with a zero coefficient
                    continue;
                }
                B.col(i, k) = j;
                B.band(i, k) = A(i, j);
            }
        // Periodic nets with fewer than 2p+1 poles alias columns: keep each once.
        if (kv.periodic() && n < width)
            for (int i = 0; i < n; ++i)
                for (int k = 0; k < width; ++k)
                    for (int k2 = 0; k2 < k; ++k2)
                        if (B.col(i, k2) == B.col(i, k)) B.band(i, k) = 0.0;
        return B;
    };
    Direction dir;
    dir.M = to_band(Md);
    dir.K1 = to_band(K1);
    dir.K2 = to_band(K2);
    return dir;
}

KroneckerOperator::Banded KroneckerOperator::Banded::combined(double a, const Banded& B, double b) const {
    Banded out = *this;
    out.band = a * band + b * B.band;
    return out;
}

double KroneckerOperator::Banded::diag(int i) const {
    double d = 0;
    for (int k = 0; k < band.cols(); ++k)
        if (col(i, k) == i) d += band(i, k);
    return d;
}

KroneckerOperator::KroneckerOperator(const Patch& patch) : mat_(patch.material) {
    const Model& m = patch.model;
    nu_ = m.count(0);
    nv_ = m.count(1);
    Eigen::VectorXd a, b;
    separate(m, a, b);
    u_ = build(m, 0, a, patch.elements.points_per_direction(0));
    v_ = build(m, 1, b, patch.elements.points_per_direction(1));
}

// Y = Lu X Mvᵀ + Mu X Rvᵀ + c12 K1u X K1vᵀ ((A ⊗ B) vec(X) = vec(A X Bᵀ)), in
// two fused passes: along v (rows of X) into three temporaries, then along
// u. Each control point's [x y z w] is one 4-lane vector; the matrices of a
// direction share their band pattern.
// Below this many control points one thread is faster: measured on the
// 2-core build machine, two threads gained nothing up to 200 x 200 (the
// product streams its temporaries through memory; waking a passive OpenMP
// team for each of a step's dozen products costs more than it saves).
static constexpr int kParallelPoints = 65536;
static constexpr int kMaxBand = 2 * KnotVector::kMaxDegree + 1;  // width of a 1-D Gram matrix
static constexpr int kBlock = 32;  // row entries summed in registers at a time

void KroneckerOperator::apply(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    const Terms& T = terms(a, b, c);
    const int n = 4 * nu_ * nv_;
    if (scratch_.size() != size_t(3 * n)) scratch_.resize(size_t(3 * n));
    double* t1 = scratch_.data();
    double* t2 = t1 + n;
    double* t3 = t2 + n;
    const bool second = T.has_rv, cross = T.c12 != 0.0;
    const int wv = int(v_.M.band.cols()), wu = int(u_.M.band.cols());
    require(wu <= kMaxBand, "kronecker: 1-D band wider than the degree allows");
    const double* X = x.data();
    y.resize(n);
    double* Y = y.data();
#pragma omp parallel num_threads(threads_) if (threads_ > 1 && nu_ * nv_ >= kParallelPoints)
    {
#pragma omp for schedule(static)
        for (int i = 0; i < nu_; ++i)
        {
            using V8 = Eigen::Matrix<double, 8, 1>;
            // Two neighbouring points at once: their k-th band neighbours
            // are adjacent, so one 8-wide load serves both.
            for (size_t q = 0; q < T.pair_j.size(); ++q) {
                const int j = T.pair_j[q];
                const double* base = X + 4 * (i * nv_ + v_.M.col(j, 0));
                const double* cf = T.pair_coef.data() + q * size_t(wv) * 24;
                // Even and odd band entries in separate sums: six chains of
                // multiply-adds in flight instead of three.
                V8 a1 = V8::Zero(), a2 = V8::Zero(), a3 = V8::Zero();
                V8 b1 = V8::Zero(), b2 = V8::Zero(), b3 = V8::Zero();
                int k = 0;
                for (; k + 1 < wv; k += 2) {
                    const Eigen::Map<const V8> xs(base + 4 * k), xo(base + 4 * k + 4);
                    a1 += Eigen::Map<const V8>(cf + 24 * k).cwiseProduct(xs);
                    a2 += Eigen::Map<const V8>(cf + 24 * k + 8).cwiseProduct(xs);
                    a3 += Eigen::Map<const V8>(cf + 24 * k + 16).cwiseProduct(xs);
                    b1 += Eigen::Map<const V8>(cf + 24 * k + 24).cwiseProduct(xo);
                    b2 += Eigen::Map<const V8>(cf + 24 * k + 32).cwiseProduct(xo);
                    b3 += Eigen::Map<const V8>(cf + 24 * k + 40).cwiseProduct(xo);
                }
                if (k < wv) {
                    const Eigen::Map<const V8> xs(base + 4 * k);
                    a1 += Eigen::Map<const V8>(cf + 24 * k).cwiseProduct(xs);
                    a2 += Eigen::Map<const V8>(cf + 24 * k + 8).cwiseProduct(xs);
                    a3 += Eigen::Map<const V8>(cf + 24 * k + 16).cwiseProduct(xs);
                }
                a1 += b1, a2 += b2, a3 += b3;
                const int o = 4 * (i * nv_ + j);
                Eigen::Map<V8>(t1 + o) = a1;
                Eigen::Map<V8>(t2 + o) = a2;
                Eigen::Map<V8>(t3 + o) = a3;
            }
            for (const int j : T.single_j) {
                // A point's [x y z w] as one vector register.
                Eigen::Vector4d a1 = Eigen::Vector4d::Zero(), a2 = a1, a3 = a1;
                for (int k = 0; k < wv; ++k) {
                    const Eigen::Map<const Eigen::Vector4d> xs(X + 4 * (i * nv_ + v_.M.col(j, k)));
                    a1 += v_.M.band(j, k) * xs;
                    a2 += T.Rv.band(j, k) * xs;
                    a3 += v_.K1.band(j, k) * xs;
                }
                const int o = 4 * (i * nv_ + j);
                Eigen::Map<Eigen::Vector4d>(t1 + o) = a1;
                Eigen::Map<Eigen::Vector4d>(t2 + o) = a2;
                Eigen::Map<Eigen::Vector4d>(t3 + o) = a3;
            }
        }
#pragma omp for schedule(static)
        for (int i = 0; i < nu_; ++i) {
            double* yr = Y + 4 * (i * nv_);
            const double* s[3][kMaxBand];
            double l[3][kMaxBand];
            for (int k = 0; k < wu; ++k) {
                const int row = 4 * (u_.M.col(i, k) * nv_);
                l[0][k] = T.Lu.band(i, k), l[1][k] = second ? u_.M.band(i, k) : 0.0;
                l[2][k] = cross ? T.c12 * u_.K1.band(i, k) : 0.0;
                s[0][k] = t1 + row, s[1][k] = t2 + row, s[2][k] = t3 + row;
            }
            // Blocks of the row summed over the band in registers: y is
            // written once, not once per band entry (nor cleared before).
            const int len = 4 * nv_;
            for (int j0 = 0; j0 < len; j0 += kBlock) {
                double acc[kBlock] = {};
                if (j0 + kBlock <= len) {
                    for (int k = 0; k < wu; ++k)
                        for (int j = 0; j < kBlock; ++j)
                            acc[j] += l[0][k] * s[0][k][j0 + j] + l[1][k] * s[1][k][j0 + j] + l[2][k] * s[2][k][j0 + j];
                    for (int j = 0; j < kBlock; ++j) yr[j0 + j] = acc[j];
                } else {
                    for (int k = 0; k < wu; ++k)
                        for (int j = 0; j < len - j0; ++j)
                            acc[j] += l[0][k] * s[0][k][j0 + j] + l[1][k] * s[1][k][j0 + j] + l[2][k] * s[2][k][j0 + j];
                    for (int j = 0; j < len - j0; ++j) yr[j0 + j] = acc[j];
                }
            }
            for (int j = 3; j < len; j += 4) yr[j] = 0.0;  // weights are frozen
        }
    }
}

const KroneckerOperator::Terms& KroneckerOperator::terms(double a, double b, double c) const {
    // A step uses two or three combinations in turn: keep a few.
    for (const Terms& t : cache_)
        if (t.a == a && t.b == b && t.c == c) return t;
    if (cache_.size() >= 4) cache_.erase(cache_.begin());
    cache_.emplace_back();
    Terms& cached_ = cache_.back();
    {
        const double m0 = a * mat_.mu + b * mat_.gamma;
        cached_.Lu = u_.M.combined(m0, u_.K1, c * mat_.alpha[0]).combined(1.0, u_.K2, c * mat_.beta[0]);
        cached_.Rv = v_.K1.combined(c * mat_.alpha[1], v_.K2, c * mat_.beta[2]);
        cached_.has_rv = c * mat_.alpha[1] != 0.0 || c * mat_.beta[2] != 0.0;
        cached_.c12 = c * mat_.beta[1];
        pair_points(cached_);
        cached_.a = a, cached_.b = b, cached_.c = c;
        cached_.valid = true;
    }
    return cached_;
}

// Points j, j + 1 whose bands are the same run of columns shifted by one
// (the interior of every knot vector) go in pairs; their coefficients are
// laid out per band entry as [Mv(j) x4, Mv(j+1) x4, Rv .., K1v ..].
void KroneckerOperator::pair_points(Terms& T) const {
    const int wv = int(v_.M.band.cols());
    auto regular = [&](int j) {
        const int c0 = v_.M.col(j, 0);
        for (int k = 0; k < wv; ++k)
            if (v_.M.col(j, k) != c0 + k || v_.M.col(j + 1, k) != c0 + 1 + k || T.Rv.col(j, k) != c0 + k ||
                T.Rv.col(j + 1, k) != c0 + 1 + k || v_.K1.col(j, k) != c0 + k || v_.K1.col(j + 1, k) != c0 + 1 + k)
                return false;
        return c0 >= 0 && c0 + wv < nv_;
    };
    T.pair_j.clear(), T.single_j.clear(), T.pair_coef.clear();
    for (int j = 0; j < nv_;) {
        if (j + 1 < nv_ && regular(j)) {
            T.pair_j.push_back(j);
            for (int k = 0; k < wv; ++k)
                for (const Banded* B : {static_cast<const Banded*>(&v_.M), static_cast<const Banded*>(&T.Rv), static_cast<const Banded*>(&v_.K1)})
                    for (int h = 0; h < 2; ++h)
                        for (int l = 0; l < 4; ++l) T.pair_coef.push_back(B->band(j + h, k));
            j += 2;
        } else {
            T.single_j.push_back(j++);
        }
    }
}

Eigen::VectorXd KroneckerOperator::diagonal(double a, double b, double c) const {
    const Terms& T = terms(a, b, c);
    if (T.diag.size()) return T.diag;
    Terms& cached_ = const_cast<Terms&>(T);
    const double m0 = a * mat_.mu + b * mat_.gamma;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(4 * nu_ * nv_);
    for (int i = 0; i < nu_; ++i)
        for (int j = 0; j < nv_; ++j) {
            double mu = u_.M.diag(i), k1u = u_.K1.diag(i), k2u = u_.K2.diag(i);
            double mv = v_.M.diag(j), k1v = v_.K1.diag(j), k2v = v_.K2.diag(j);
            double val = (m0 * mu + c * (mat_.alpha[0] * k1u + mat_.beta[0] * k2u)) * mv +
                         mu * c * (mat_.alpha[1] * k1v + mat_.beta[2] * k2v) + c * mat_.beta[1] * k1u * k1v;
            for (int x = 0; x < 3; ++x) d[4 * (i * nv_ + j) + x] = val;
        }
    cached_.diag = d;
    return d;
}

}  // namespace dnurbs
