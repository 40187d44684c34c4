// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/bspline_surface.hpp"

#include <cmath>
#include <string>

#include "dnurbs/errors.hpp"

namespace dnurbs {

namespace {

using Basis = Eigen::Matrix<double, 3, KnotVector::kMaxDegree + 1>;

// Span of u and the non-zero basis functions' derivatives up to `order` there
// (rows 0..order; the rows above are zero).
int basis_at(const KnotVector& kv, double t, int order, Basis& ders) {
    const double w = kv.wrap(t);
    const int s = kv.find_span(w);
    const int p = kv.degree();
    const int n = std::min(order, p);
    ders.setZero();
    kv.evaluate(s, w, n, ders.block(0, 0, n + 1, p + 1));
    return s;
}

}  // namespace

BSplineSurface::BSplineSurface(KnotVector u, KnotVector v, const Eigen::Matrix<double, Eigen::Dynamic, 3>& poles,
                               const Eigen::VectorXd& weights)
    : u_(std::move(u)), v_(std::move(v)), nv_(v_.count()) {
    const Eigen::Index n = Eigen::Index(u_.count()) * nv_;
    require(poles.rows() == n, "bspline surface: expected " + std::to_string(n) + " poles (" +
                                   std::to_string(u_.count()) + " x " + std::to_string(nv_) + "), got " +
                                   std::to_string(poles.rows()));
    require(weights.size() == n, "bspline surface: expected " + std::to_string(n) + " weights, got " +
                                     std::to_string(weights.size()));
    require(poles.allFinite(), "bspline surface: poles must be finite");
    for (Eigen::Index k = 0; k < n; ++k)
        require(std::isfinite(weights[k]) && weights[k] > 0, "bspline surface: weights must be finite and > 0");
    pw_.resize(n, 4);
    for (Eigen::Index k = 0; k < n; ++k) {
        pw_.block<1, 3>(k, 0) = poles.row(k) * weights[k];
        pw_(k, 3) = weights[k];
        if (weights[k] != weights[0]) rational_ = true;
    }
    // equal weights: the polynomial surface, evaluated without the quotient
    // (as OpenCASCADE does), so the two agree to round-off
    if (!rational_)
        for (Eigen::Index k = 0; k < n; ++k) pw_.block<1, 4>(k, 0) << poles.row(k), 1.0;
}

void BSplineSurface::evaluate(double u, double v, int order, SurfaceDerivatives& out) const {
    require(std::isfinite(u) && std::isfinite(v), "bspline surface: parameters must be finite");
    require(order >= 0 && order <= 2, "bspline surface: derivative order must be 0, 1 or 2");
    Basis nu, nv;
    const int su = basis_at(u_, u, order, nu), sv = basis_at(v_, v, order, nv);
    const int pu = u_.degree(), pv = v_.degree();
    // a[k][l]: d^k/du^k d^l/dv^l of the homogeneous sum (A, W), k + l <= order
    Eigen::Vector4d a[3][3];
    for (auto& row : a)
        for (auto& x : row) x.setZero();
    for (int r = 0; r <= pu; ++r) {
        const int i = u_.pole_of(su - pu + r);
        // the v sums of this row of poles, per v derivative
        Eigen::Vector4d row[3] = {Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()};
        for (int c = 0; c <= pv; ++c) {
            const int j = v_.pole_of(sv - pv + c);
            const Eigen::Vector4d q = pw_.row(Eigen::Index(i) * nv_ + j).transpose();
            for (int l = 0; l <= order; ++l) row[l] += nv(l, c) * q;
        }
        for (int k = 0; k <= order; ++k)
            for (int l = 0; k + l <= order; ++l) a[k][l] += nu(k, r) * row[l];
    }
    if (!rational_) {
        out.s = a[0][0].head<3>();
        if (order < 1) return;
        out.su = a[1][0].head<3>();
        out.sv = a[0][1].head<3>();
        if (order < 2) return;
        out.suu = a[2][0].head<3>();
        out.suv = a[1][1].head<3>();
        out.svv = a[0][2].head<3>();
        return;
    }
    const double w = a[0][0][3];
    const Eigen::Vector3d s = a[0][0].head<3>() / w;
    out.s = s;
    if (order < 1) return;
    // quotient rule on S = A / W (The NURBS Book, eq. 4.20)
    const double wu = a[1][0][3], wv = a[0][1][3];
    out.su = (a[1][0].head<3>() - wu * s) / w;
    out.sv = (a[0][1].head<3>() - wv * s) / w;
    if (order < 2) return;
    out.suu = (a[2][0].head<3>() - 2 * wu * out.su - a[2][0][3] * s) / w;
    out.suv = (a[1][1].head<3>() - wu * out.sv - wv * out.su - a[1][1][3] * s) / w;
    out.svv = (a[0][2].head<3>() - 2 * wv * out.sv - a[0][2][3] * s) / w;
}

}  // namespace dnurbs
