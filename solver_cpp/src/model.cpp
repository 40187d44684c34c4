// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/model.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"

namespace dnurbs {

void check_coordinates(const Eigen::VectorXd& p, int ncp) {
    require(p.size() == 4 * Eigen::Index(ncp),
            "p: expected " + std::to_string(4 * ncp) + " generalized coordinates (4 per control point), got " +
                std::to_string(p.size()));
    for (int i = 0; i < ncp; ++i) {
        for (int k = 0; k < 4; ++k)
            require(std::isfinite(p[4 * i + k]),
                    "p: control point " + std::to_string(i) + " has a non-finite coordinate");
        require(p[4 * i + 3] > 0, "weights: weight " + std::to_string(i) + " is not positive (" +
                                      std::to_string(p[4 * i + 3]) + ")");
    }
}

Model::Model(std::vector<KnotVector> bases, Eigen::VectorXd p) : bases_(std::move(bases)) {
    require(!bases_.empty() && bases_.size() <= 3, "model: 1 to 3 parametric directions");
    ncp_ = 1;
    for (const auto& b : bases_) ncp_ *= b.count();
    check_coordinates(p, ncp_);
    p_ = std::move(p);
}

int Model::nloc() const {
    int n = 1;
    for (const auto& b : bases_) n *= b.degree() + 1;
    return n;
}

void Model::set_p(const Eigen::VectorXd& p) {
    check_coordinates(p, ncp_);
    p_ = p;
}

void Model::point_basis(const double* params, PointBasis& out) const {
    for (int d = 0; d < dim(); ++d) {
        const KnotVector& kv = bases_[size_t(d)];
        require(std::isfinite(params[d]), "parameter: not finite");
        double u = kv.wrap(params[d]);
        int s = kv.find_span(u);
        out.span[d] = s;
        const int p = kv.degree();
        Eigen::MatrixXd ders(3, p + 1);
        kv.evaluate(s, u, std::min(2, p), ders.topRows(std::min(2, p) + 1));
        if (p < 2) ders.row(2).setZero();
        out.ders[d].setZero();
        out.ders[d].leftCols(p + 1) = ders;
    }
}

void Model::local_jacobian(const PointBasis& b, const Eigen::VectorXd& p, int max_order,
                           LocalJacobian& out) const {
    if (dim() == 2 && max_order == 2 && surface_order2_layout()) {
        surface_jacobian(b, p, out);
        return;
    }
    const DerivTable& table = deriv_table(dim());
    const int nt = table.count(max_order);
    const int nl = nloc();
    const int D = dim();
    int deg[3] = {0, 0, 0}, n[3] = {1, 1, 1};
    for (int d = 0; d < D; ++d) {
        deg[d] = bases_[size_t(d)].degree();
        n[d] = bases_[size_t(d)].count();
    }
    out.shape(nl, nt);
    out.s.setZero(nt, 3);
    double* R = out.R.data();    // column-major: R[k*nl + i]
    double* Wc = out.Wc.data();  // column-major: Wc[(3k+x)*nl + i]
    double* S = out.s.data();    // column-major: S[x*nt + k]
    const double* pp = p.data();

    // Tensor-product non-rational derivatives B_δ (stored in R first), and
    // the homogeneous sums W_δ = Σ w_i B_δ,i.
    double Wd[10] = {0};
    double w_of[216];
    int l = 0;
    const int n1 = D > 1 ? deg[1] : 0, n2 = D > 2 ? deg[2] : 0;
    for (int a = 0; a <= deg[0]; ++a) {
        const int g0 = bases_[0].pole_of(b.span[0] - deg[0] + a);
        for (int bb = 0; bb <= n1; ++bb) {
            const int g1 = D > 1 ? g0 * n[1] + bases_[1].pole_of(b.span[1] - deg[1] + bb) : g0;
            for (int c = 0; c <= n2; ++c, ++l) {
                const int g = D > 2 ? g1 * n[2] + bases_[2].pole_of(b.span[2] - deg[2] + c) : g1;
                out.cp[size_t(l)] = g;
                const double w = pp[4 * g + 3];
                w_of[l] = w;
                for (int k = 0; k < nt; ++k) {
                    const MultiIndex& m = table.terms[size_t(k)];
                    double v = b.ders[0](m[0], a);
                    if (D > 1) v *= b.ders[1](m[1], bb);
                    if (D > 2) v *= b.ders[2](m[2], c);
                    R[k * nl + l] = v;
                    Wd[k] += w * v;
                }
            }
        }
    }
    const double W = Wd[0];
    if (!(W > 0) || !std::isfinite(W))
        throw NumericalError("model: the rational denominator is not positive at this point");
    const double invW = 1.0 / W;

    // Rational derivatives by Leibniz: R_δ W = w B_δ - Σ C R_δ' W_(δ-δ').
    for (int k = 0; k < nt; ++k) {
        double* Rk = R + k * nl;
        for (int i = 0; i < nl; ++i) Rk[i] *= w_of[i];
        for (const auto& pr : table.leibniz[size_t(k)]) {
            const double c = pr.coeff * Wd[pr.rest];
            const double* Rs = R + pr.sub * nl;
            for (int i = 0; i < nl; ++i) Rk[i] -= c * Rs[i];
        }
        for (int i = 0; i < nl; ++i) Rk[i] *= invW;
    }
    // s_δ = Σ R_δ,i p_i.
    for (int i = 0; i < nl; ++i) {
        const double* P = pp + 4 * out.cp[size_t(i)];
        for (int k = 0; k < nt; ++k) {
            const double r = R[k * nl + i];
            S[k] += r * P[0];
            S[nt + k] += r * P[1];
            S[2 * nt + k] += r * P[2];
        }
    }
    // Weight columns: ∂^δ [ (R_i / w_i) (p_i - s) ] (§4.1, derived term by term).
    double inv_w[216], Px[3][216];
    for (int i = 0; i < nl; ++i) {
        inv_w[i] = 1.0 / w_of[i];
        const double* P = pp + 4 * out.cp[size_t(i)];
        for (int x = 0; x < 3; ++x) Px[x][i] = P[x];
    }
    for (int k = 0; k < nt; ++k) {
        const auto& pairs = table.leibniz[size_t(k)];
        for (int x = 0; x < 3; ++x) {
            double* col = Wc + (3 * k + x) * nl;
            const double s0 = S[x * nt];
            const double* Rk = R + k * nl;
            for (int i = 0; i < nl; ++i) col[i] = Rk[i] * (Px[x][i] - s0);
            for (const auto& pr : pairs) {
                const double c = pr.coeff * S[x * nt + pr.rest];
                const double* Rs = R + pr.sub * nl;
                for (int i = 0; i < nl; ++i) col[i] -= c * Rs[i];
            }
            for (int i = 0; i < nl; ++i) col[i] *= inv_w[i];
        }
    }
}

void Model::local_jacobian(const double* params, int max_order, LocalJacobian& out) const {
    PointBasis b;
    point_basis(params, b);
    local_jacobian(b, p_, max_order, out);
}

Eigen::MatrixXd Model::evaluate(const double* params, int max_order) const {
    LocalJacobian J;
    local_jacobian(params, max_order, J);
    return J.s;
}

Eigen::MatrixXd Model::dense_jacobian(const double* params, int term) const {
    const DerivTable& table = deriv_table(dim());
    require(term >= 0 && term < int(table.terms.size()), "jacobian: derivative term out of range");
    const MultiIndex& m = table.terms[size_t(term)];
    LocalJacobian J;
    local_jacobian(params, m[0] + m[1] + m[2], J);
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(3, ndof());
    for (int i = 0; i < J.nloc(); ++i) {
        const int g = J.cp[size_t(i)];
        for (int x = 0; x < 3; ++x) out(x, 4 * g + x) += J.R(i, term);
        out.block<3, 1>(0, 4 * g + 3) += J.Wc.block<1, 3>(i, 3 * term).transpose();
    }
    return out;
}

}  // namespace dnurbs
