// SPDX-License-Identifier: GPL-3.0-or-later
// The local Jacobian of a surface with derivatives to order 2 (eqs. 4-9 and
// their parametric derivatives), the case every surface step evaluates at
// every quadrature point: the six terms (1, u, v, uu, uv, vv) and their
// Leibniz expansions written out, on fixed-size arrays. Same results as the
// general path of model.cpp (tests compare both against finite differences).
#include <cmath>

#include "dnurbs/derivs.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/model.hpp"

namespace dnurbs {

namespace {
constexpr int kTerms = 6;  // 1, u, v, uu, uv, vv (derivs.hpp order)
constexpr int kMaxLocal = (KnotVector::kMaxDegree + 1) * (KnotVector::kMaxDegree + 1);
}  // namespace

bool Model::surface_order2_layout() {
    static const bool ok = [] {
        const DerivTable& t = deriv_table(2);
        const MultiIndex want[kTerms] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {1, 1, 0}, {0, 2, 0}};
        if (t.count(2) != kTerms) return false;
        for (int k = 0; k < kTerms; ++k)
            if (t.terms[size_t(k)] != want[k]) return false;
        return true;
    }();
    return ok;
}

namespace {

// PU, PV: the degrees when known at compile time (the common ones: loops of
// fixed length vectorize), or -1 to read them from the bases.
template <int PU, int PV>
void order2_jacobian(const KnotVector& bu, const KnotVector& bv, const PointBasis& b, const Eigen::VectorXd& p,
                     LocalJacobian& out) {
    const int pu = PU >= 0 ? PU : bu.degree(), pv = PV >= 0 ? PV : bv.degree();
    const int nv = bv.count();
    constexpr int kNl = PU >= 0 && PV >= 0 ? (PU + 1) * (PV + 1) : -1;
    const int nl = kNl > 0 ? kNl : (pu + 1) * (pv + 1);
    out.shape(nl, kTerms);
    out.s.resize(kTerms, 3);
    double* R = out.R.data();    // column-major: R[k*nl + i]
    double* Wc = out.Wc.data();  // column-major: Wc[(3k+x)*nl + i]
    const double* pp = p.data();

    // Tensor products B_δ,i (into R first), the sums W_δ of w_i B_δ,i.
    alignas(64) double w[kMaxLocal], P[3][kMaxLocal], rho[kTerms][kMaxLocal];
    // Derivatives of the homogeneous point Σ w B [p, 1]: four lanes at once.
    Eigen::Array4d H[kTerms];
    for (auto& h : H) h.setZero();
    const auto& du = b.ders[0];
    const auto& dv = b.ders[1];
    int l = 0;
    for (int a = 0; a <= pu; ++a) {
        const int row = bu.pole_of(b.span[0] - pu + a) * nv;
        const double u0 = du(0, a), u1 = du(1, a), u2 = du(2, a);
        for (int c = 0; c <= pv; ++c, ++l) {
            const int g = row + bv.pole_of(b.span[1] - pv + c);
            out.cp[size_t(l)] = g;
            const double* q = pp + 4 * g;
            const double wi = q[3];
            w[l] = wi;
            P[0][l] = q[0], P[1][l] = q[1], P[2][l] = q[2];
            const double v0 = dv(0, c), v1 = dv(1, c), v2 = dv(2, c);
            const double bt[kTerms] = {u0 * v0, u1 * v0, u0 * v1, u2 * v0, u1 * v1, u0 * v2};
            const Eigen::Array4d hq(wi * q[0], wi * q[1], wi * q[2], wi);
            for (int k = 0; k < kTerms; ++k) {
                R[k * nl + l] = bt[k];
                H[k] += bt[k] * hq;
            }
        }
    }
    double Wd[kTerms], Hd[kTerms][3];
    for (int k = 0; k < kTerms; ++k) {
        Wd[k] = H[k][3];
        for (int x = 0; x < 3; ++x) Hd[k][x] = H[k][x];
    }
    const double W = Wd[0];
    if (!(W > 0) || !std::isfinite(W))
        throw NumericalError("model: the rational denominator is not positive at this point");
    const double iW = 1.0 / W;

    // Rational derivatives by Leibniz, ρ_δ W = B_δ - Σ C ρ_δ' W_(δ-δ'), for
    // ρ = R / w: the weight columns need ρ, the positions R = w ρ.
    double* R0 = R;
    double* R1 = R + nl;
    double* R2 = R + 2 * nl;
    double* R3 = R + 3 * nl;
    double* R4 = R + 4 * nl;
    double* R5 = R + 5 * nl;
    for (int i = 0; i < nl; ++i) {
        const double r0 = R0[i] * iW;
        const double r1 = (R1[i] - r0 * Wd[1]) * iW;
        const double r2 = (R2[i] - r0 * Wd[2]) * iW;
        const double r3 = (R3[i] - 2.0 * r1 * Wd[1] - r0 * Wd[3]) * iW;
        const double r4 = (R4[i] - r1 * Wd[2] - r2 * Wd[1] - r0 * Wd[4]) * iW;
        const double r5 = (R5[i] - 2.0 * r2 * Wd[2] - r0 * Wd[5]) * iW;
        rho[0][i] = r0, rho[1][i] = r1, rho[2][i] = r2, rho[3][i] = r3, rho[4][i] = r4, rho[5][i] = r5;
        const double wi = w[i];
        R0[i] = wi * r0, R1[i] = wi * r1, R2[i] = wi * r2, R3[i] = wi * r3, R4[i] = wi * r4, R5[i] = wi * r5;
    }
    // s_δ by the same Leibniz rule from the homogeneous sums (no reductions
    // over the local points).
    double s[kTerms][3];
    for (int x = 0; x < 3; ++x) {
        s[0][x] = Hd[0][x] * iW;
        s[1][x] = (Hd[1][x] - Wd[1] * s[0][x]) * iW;
        s[2][x] = (Hd[2][x] - Wd[2] * s[0][x]) * iW;
        s[3][x] = (Hd[3][x] - 2.0 * Wd[1] * s[1][x] - Wd[3] * s[0][x]) * iW;
        s[4][x] = (Hd[4][x] - Wd[1] * s[2][x] - Wd[2] * s[1][x] - Wd[4] * s[0][x]) * iW;
        s[5][x] = (Hd[5][x] - 2.0 * Wd[2] * s[2][x] - Wd[5] * s[0][x]) * iW;
    }
    for (int k = 0; k < kTerms; ++k)
        for (int x = 0; x < 3; ++x) out.s(k, x) = s[k][x];
    // Weight columns ∂^δ [ρ_i (p_i - s)] (§4.1): the same Leibniz pattern
    // with the s derivatives in place of W's.
    for (int x = 0; x < 3; ++x) {
        double* C0 = Wc + (0 + x) * nl;
        double* C1 = Wc + (3 + x) * nl;
        double* C2 = Wc + (6 + x) * nl;
        double* C3 = Wc + (9 + x) * nl;
        double* C4 = Wc + (12 + x) * nl;
        double* C5 = Wc + (15 + x) * nl;
        const double s0 = s[0][x], s1 = s[1][x], s2 = s[2][x], s3 = s[3][x], s4 = s[4][x], s5 = s[5][x];
        for (int i = 0; i < nl; ++i) {
            const double d = P[x][i] - s0;
            C0[i] = rho[0][i] * d;
            C1[i] = rho[1][i] * d - rho[0][i] * s1;
            C2[i] = rho[2][i] * d - rho[0][i] * s2;
            C3[i] = rho[3][i] * d - 2.0 * rho[1][i] * s1 - rho[0][i] * s3;
            C4[i] = rho[4][i] * d - rho[1][i] * s2 - rho[2][i] * s1 - rho[0][i] * s4;
            C5[i] = rho[5][i] * d - 2.0 * rho[2][i] * s2 - rho[0][i] * s5;
        }
    }
}

}  // namespace

void Model::surface_jacobian(const PointBasis& b, const Eigen::VectorXd& p, LocalJacobian& out) const {
    const KnotVector &bu = bases_[0], &bv = bases_[1];
    const int pu = bu.degree(), pv = bv.degree();
    if (pu == 3 && pv == 3) return order2_jacobian<3, 3>(bu, bv, b, p, out);
    if (pu == 2 && pv == 2) return order2_jacobian<2, 2>(bu, bv, b, p, out);
    if (pu == 3 && pv == 2) return order2_jacobian<3, 2>(bu, bv, b, p, out);
    if (pu == 2 && pv == 3) return order2_jacobian<2, 3>(bu, bv, b, p, out);
    if (pu == 5 && pv == 5) return order2_jacobian<5, 5>(bu, bv, b, p, out);
    order2_jacobian<-1, -1>(bu, bv, b, p, out);
}

}  // namespace dnurbs
