// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/spline_surface.hpp"

#include <string>

#include "dnurbs/errors.hpp"

namespace dnurbs {

namespace {

using Ders = Eigen::Matrix<double, 3, KnotVector::kMaxDegree + 1>;

// Span of u and the p + 1 non-zero functions with their first two derivatives
// (rows 0..2; zero beyond the degree).
int basis_at(const KnotVector& kv, double& u, Ders& ders) {
    u = kv.wrap(u);
    const int s = kv.find_span(u);
    const int p = kv.degree();
    const int order = p < 2 ? p : 2;
    ders.setZero();
    kv.evaluate(s, u, order, ders.topLeftCorner(order + 1, p + 1));
    return s;
}

}  // namespace

SplineSurface::SplineSurface(KnotVector u, KnotVector v, Poles poles)
    : u_(std::move(u)), v_(std::move(v)), poles_(std::move(poles)) {
    const Eigen::Index expected = Eigen::Index(u_.count()) * v_.count();
    require(poles_.rows() == expected, "spline surface: expected " + std::to_string(u_.count()) + " x " +
                                           std::to_string(v_.count()) + " poles, got " +
                                           std::to_string(poles_.rows()));
    require(poles_.allFinite(), "spline surface: poles contain NaN or infinite values");
}

SurfaceDerivatives SplineSurface::derivatives(double u, double v) const {
    Ders du, dv;
    const int su = basis_at(u_, u, du), sv = basis_at(v_, v, dv);
    const int pu = u_.degree(), pv = v_.degree(), nv = v_.count();
    // The sums run over the poles less the span's first one: the functions sum to
    // one and their derivatives to zero, so this changes nothing but the
    // round-off, which then scales with the span's size instead of the distance
    // to the origin (the derivatives of a short span carry 1 / h factors).
    const Eigen::Vector3d ref =
        poles_.row(Eigen::Index(u_.pole_of(su - pu)) * nv + v_.pole_of(sv - pv)).transpose();
    Eigen::Vector3d s = Eigen::Vector3d::Zero(), s_u = s, s_v = s, s_uu = s, s_uv = s, s_vv = s;
    for (int a = 0; a <= pu; ++a) {
        const int i = u_.pole_of(su - pu + a);
        // r0, r1, r2: the v-derivatives 0, 1, 2 of sum_j N_j(v) P_ij along row i
        Eigen::Vector3d r0 = Eigen::Vector3d::Zero(), r1 = r0, r2 = r0;
        for (int b = 0; b <= pv; ++b) {
            const int j = v_.pole_of(sv - pv + b);
            const Eigen::Vector3d p = poles_.row(Eigen::Index(i) * nv + j).transpose() - ref;
            r0 += dv(0, b) * p;
            r1 += dv(1, b) * p;
            r2 += dv(2, b) * p;
        }
        s += du(0, a) * r0;
        s_u += du(1, a) * r0;
        s_uu += du(2, a) * r0;
        s_v += du(0, a) * r1;
        s_uv += du(1, a) * r1;
        s_vv += du(0, a) * r2;
    }
    return {ref + s, s_u, s_v, s_uu, s_uv, s_vv};
}

}  // namespace dnurbs
