// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/bspline_surface.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dnurbs/errors.hpp"

namespace dnurbs {

namespace {

// a / b with 0 / 0 = 0: a basis function over an empty knot interval vanishes
double ratio(double a, double b) { return b == 0.0 ? 0.0 : a / b; }

void check_open_knots(const std::vector<double>& t, int p, int n) {
    require(int(t.size()) == n + p + 1, "knots: expected n + degree + 1 = " + std::to_string(n + p + 1) +
                                            " values, got " + std::to_string(t.size()));
    for (size_t i = 0; i < t.size(); ++i)
        if (!(std::isfinite(t[i]) && (i == 0 || t[i] >= t[i - 1])))
            throw InvalidArgument("knots: must be finite and non-decreasing");
    require(t[size_t(n)] > t[size_t(p)], "knots: the parametric domain [t_p, t_n] is empty");
}

}  // namespace

SplineDirection::SplineDirection(const std::vector<double>& knots, int degree, int n, bool periodic)
    : small_(degree <= KnotVector::kMaxDegree), p_(degree), n_(n) {
    require(degree >= 1 && degree <= kMaxDegree,
            "degree: must be between 1 and " + std::to_string(kMaxDegree) + ", got " + std::to_string(degree));
    if (small_) {
        basis_ = KnotVector(knots, degree, n, periodic);
        return;
    }
    require(!periodic, "degree: a periodic direction is limited to degree " +
                           std::to_string(KnotVector::kMaxDegree));
    require(n >= degree + 1, "poles: too few for degree " + std::to_string(degree));
    check_open_knots(knots, degree, n);
    t_ = knots;
}

int SplineDirection::span_of(double u) const {
    // last non-empty span [t_s, t_s+1] of the domain with t_s <= u (the end
    // spans beyond the domain's ends)
    const auto first = t_.begin() + p_, last = t_.begin() + n_;
    int s = int(std::upper_bound(first, last, u) - t_.begin()) - 1;
    s = std::max(s, p_);
    while (s > p_ && !(t_[size_t(s + 1)] > t_[size_t(s)])) --s;
    while (!(t_[size_t(s + 1)] > t_[size_t(s)])) ++s;  // the first span itself may be empty
    return s;
}

int SplineDirection::evaluate(double u, int order, Eigen::Matrix<double, 3, kMaxDegree + 1>& ders) const {
    const int p = p_;
    const int n = std::min(order, p);
    ders.leftCols(p + 1).setZero();  // the columns read (r <= degree)
    if (small_) {
        const double w = basis_.wrap(u);
        const int s = basis_.find_span(w);
        basis_.evaluate(s, w, n, ders.block(0, 0, n + 1, p + 1));
        return s - p;
    }
    const int s = span_of(u);
    const std::vector<double>& t = t_;
    // low[q][r] = N_{s-q+r, q}(u), the degree-q functions alive in span s
    double low[kMaxDegree + 1][kMaxDegree + 1];
    // N_{i,q} for any i (zero off span s)
    auto N = [&](int q, int i) {
        const int r = i - (s - q);
        return (r < 0 || r > q) ? 0.0 : low[q][r];
    };
    low[0][0] = 1.0;
    // Cox-de Boor (The NURBS Book, eq. 2.5), degree by degree
    for (int q = 1; q <= p; ++q)
        for (int i = s - q; i <= s; ++i)
            low[q][i - (s - q)] = ratio(u - t[size_t(i)], t[size_t(i + q)] - t[size_t(i)]) * N(q - 1, i) +
                                  ratio(t[size_t(i + q + 1)] - u, t[size_t(i + q + 1)] - t[size_t(i + 1)]) *
                                      N(q - 1, i + 1);
    // d/du N_{i,q} = q (N_{i,q-1} / (t_{i+q} - t_i) - N_{i+1,q-1} / (t_{i+q+1} - t_{i+1}))
    auto dN = [&](int q, int i) {
        return q * (ratio(N(q - 1, i), t[size_t(i + q)] - t[size_t(i)]) -
                    ratio(N(q - 1, i + 1), t[size_t(i + q + 1)] - t[size_t(i + 1)]));
    };
    for (int r = 0; r <= p; ++r) {
        const int i = s - p + r;
        ders(0, r) = low[p][r];
        if (n >= 1) ders(1, r) = dN(p, i);
        if (n >= 2)
            ders(2, r) = p * (ratio(dN(p - 1, i), t[size_t(i + p)] - t[size_t(i)]) -
                              ratio(dN(p - 1, i + 1), t[size_t(i + p + 1)] - t[size_t(i + 1)]));
    }
    return s - p;
}

BSplineSurface::BSplineSurface(SplineDirection u, SplineDirection v,
                               const Eigen::Matrix<double, Eigen::Dynamic, 3>& poles, const Eigen::VectorXd& weights,
                               Sums sums)
    : u_(std::move(u)), v_(std::move(v)), nv_(v_.count()), sums_(sums) {
    const Eigen::Index n = Eigen::Index(u_.count()) * nv_;
    require(poles.rows() == n, "bspline surface: expected " + std::to_string(n) + " poles (" +
                                   std::to_string(u_.count()) + " x " + std::to_string(nv_) + "), got " +
                                   std::to_string(poles.rows()));
    require(weights.size() == n, "bspline surface: expected " + std::to_string(n) + " weights, got " +
                                     std::to_string(weights.size()));
    require(poles.allFinite(), "bspline surface: poles must be finite");
    for (Eigen::Index k = 0; k < n; ++k) {
        if (!(std::isfinite(weights[k]) && weights[k] > 0))
            throw InvalidArgument("bspline surface: weights must be finite and > 0");
        if (weights[k] != weights[0]) rational_ = true;
    }
    // equal weights: the polynomial surface, evaluated without the quotient
    // (as OpenCASCADE does), so the two agree to round-off
    const bool homogeneous = rational_ && sums_ == Sums::AsOpenCascade;
    pw_.resize(n, 4);
    for (Eigen::Index k = 0; k < n; ++k) {
        const double w = rational_ ? weights[k] : 1.0;
        pw_.block<1, 3>(k, 0) = homogeneous ? Eigen::RowVector3d(poles.row(k) * w) : Eigen::RowVector3d(poles.row(k));
        pw_(k, 3) = w;
    }
}

// P - 0 and 0 + S are exact: with a zero reference the sums are OpenCASCADE's.
Eigen::Vector4d BSplineSurface::reference(int bu, int bv) const {
    Eigen::Vector4d ref = Eigen::Vector4d::Zero();
    if (sums_ == Sums::SpanRelative)
        ref.head<3>() = pw_.block<1, 3>(Eigen::Index(u_.pole_of(bu)) * nv_ + v_.pole_of(bv), 0).transpose();
    return ref;
}

template <int Order>
void BSplineSurface::sums(const Ders& nu, int bu, const Ders& nv, int bv, const Eigen::Vector4d& ref,
                          Eigen::Vector4d (&a)[3][3]) const {
    const int pu = u_.degree(), pv = v_.degree();
    // span-relative rational: the weights enter here, q = (w (P - P_ref), w)
    const bool weigh = rational_ && sums_ == Sums::SpanRelative;
    for (int k = 0; k <= Order; ++k)
        for (int l = 0; k + l <= Order; ++l) a[k][l].setZero();
    // the span's pole columns, once (a periodic direction wraps them)
    Eigen::Index column[SplineDirection::kMaxDegree + 1];
    for (int c = 0; c <= pv; ++c) column[c] = v_.pole_of(bv + c);
    for (int r = 0; r <= pu; ++r) {
        const Eigen::Index i = Eigen::Index(u_.pole_of(bu + r)) * nv_;
        // the v sums of this row of poles, per v derivative
        Eigen::Vector4d row[Order + 1];
        for (auto& x : row) x.setZero();
        for (int c = 0; c <= pv; ++c) {
            Eigen::Vector4d q = pw_.row(i + column[c]).transpose() - ref;
            if (weigh) q.head<3>() *= q[3];
            for (int l = 0; l <= Order; ++l) row[l] += nv(l, c) * q;
        }
        for (int k = 0; k <= Order; ++k)
            for (int l = 0; k + l <= Order; ++l) a[k][l] += nu(k, r) * row[l];
    }
}

void BSplineSurface::evaluate(double u, double v, int order, SurfaceDerivatives& out) const {
    if (!(std::isfinite(u) && std::isfinite(v)))
        throw InvalidArgument("bspline surface: parameters must be finite");
    if (!(order >= 0 && order <= 2))
        throw InvalidArgument("bspline surface: derivative order must be 0, 1 or 2");
    Ders nu, nv;
    const int bu = u_.evaluate(u, order, nu), bv = v_.evaluate(v, order, nv);
    const Eigen::Vector4d ref = reference(bu, bv);
    // a[k][l]: d^k/du^k d^l/dv^l of the sums (A, W); S = P_ref + A / W (A
    // alone when polynomial: W = 1)
    Eigen::Vector4d a[3][3];
    switch (order) {
    case 0: sums<0>(nu, bu, nv, bv, ref, a); break;
    case 1: sums<1>(nu, bu, nv, bv, ref, a); break;
    default: sums<2>(nu, bu, nv, bv, ref, a); break;
    }
    if (!rational_) {
        out.s = ref.head<3>() + a[0][0].head<3>();
        if (order < 1) return;
        out.su = a[1][0].head<3>();
        out.sv = a[0][1].head<3>();
        if (order < 2) return;
        out.suu = a[2][0].head<3>();
        out.suv = a[1][1].head<3>();
        out.svv = a[0][2].head<3>();
        return;
    }
    // quotient rule on S - P_ref = A / W (The NURBS Book, eq. 4.20)
    const double w = a[0][0][3];
    const Eigen::Vector3d s = a[0][0].head<3>() / w;
    out.s = ref.head<3>() + s;
    if (order < 1) return;
    const double wu = a[1][0][3], wv = a[0][1][3];
    out.su = (a[1][0].head<3>() - wu * s) / w;
    out.sv = (a[0][1].head<3>() - wv * s) / w;
    if (order < 2) return;
    out.suu = (a[2][0].head<3>() - 2 * wu * out.su - a[2][0][3] * s) / w;
    out.suv = (a[1][1].head<3>() - wu * out.sv - wv * out.su - a[1][1][3] * s) / w;
    out.svv = (a[0][2].head<3>() - 2 * wv * out.sv - a[0][2][3] * s) / w;
}

}  // namespace dnurbs
