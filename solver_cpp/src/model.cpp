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
    const DerivTable& table = deriv_table(dim());
    const int nt = table.count(max_order);
    const int nl = nloc();
    const int D = dim();
    int deg[3] = {0, 0, 0}, n[3] = {1, 1, 1};
    for (int d = 0; d < D; ++d) {
        deg[d] = bases_[size_t(d)].degree();
        n[d] = bases_[size_t(d)].count();
    }
    out.nterms = nt;
    out.cp.resize(size_t(nl));
    out.R.resize(nl, nt);
    out.Wc.resize(nl, 3 * nt);
    out.s.setZero(nt, 3);

    // Tensor-product non-rational derivatives B_δ (stored in R first), and
    // the homogeneous sums W_δ = Σ w_i B_δ,i.
    double Wd[10] = {0};
    int l = 0;
    for (int a = 0; a <= deg[0]; ++a)
        for (int bb = 0; bb <= (D > 1 ? deg[1] : 0); ++bb)
            for (int c = 0; c <= (D > 2 ? deg[2] : 0); ++c, ++l) {
                int loc[3] = {a, bb, c};
                int g = 0;
                for (int d = 0; d < D; ++d) {
                    const KnotVector& kv = bases_[size_t(d)];
                    g = g * n[d] + kv.pole_of(b.span[d] - deg[d] + loc[d]);
                }
                out.cp[size_t(l)] = g;
                const double w = p[4 * g + 3];
                for (int k = 0; k < nt; ++k) {
                    const MultiIndex& m = table.terms[size_t(k)];
                    double v = 1.0;
                    for (int d = 0; d < D; ++d) v *= b.ders[d](m[size_t(d)], loc[d]);
                    out.R(l, k) = v;
                    Wd[k] += w * v;
                }
            }
    const double W = Wd[0];
    if (!(W > 0) || !std::isfinite(W))
        throw NumericalError("model: the rational denominator is not positive at this point");

    // Rational derivatives by Leibniz: R_δ W = w B_δ - Σ C R_δ' W_(δ-δ').
    for (int i = 0; i < nl; ++i) {
        const double w = p[4 * out.cp[size_t(i)] + 3];
        for (int k = 0; k < nt; ++k) {
            double v = w * out.R(i, k);
            for (const auto& pr : table.leibniz[size_t(k)]) v -= pr.coeff * out.R(i, pr.sub) * Wd[pr.rest];
            out.R(i, k) = v / W;
        }
    }
    for (int i = 0; i < nl; ++i) {
        const Eigen::Vector3d P = p.segment<3>(4 * out.cp[size_t(i)]);
        for (int k = 0; k < nt; ++k) out.s.row(k) += out.R(i, k) * P.transpose();
    }
    // Weight columns: ∂^δ [ (R_i / w_i) (p_i - s) ] (§4.1, derived term by term).
    for (int i = 0; i < nl; ++i) {
        const int g = out.cp[size_t(i)];
        const Eigen::Vector3d P = p.segment<3>(4 * g);
        const double inv_w = 1.0 / p[4 * g + 3];
        for (int k = 0; k < nt; ++k) {
            Eigen::Vector3d v = out.R(i, k) * (P - out.s.row(0).transpose());
            for (const auto& pr : table.leibniz[size_t(k)])
                v -= pr.coeff * out.R(i, pr.sub) * out.s.row(pr.rest).transpose();
            out.Wc.block<1, 3>(i, 3 * k) = inv_w * v.transpose();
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
