// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/element_matrices.hpp"

#include <cmath>

namespace dnurbs {

void Blocks::set_zero(int nloc, bool weights) {
    S.setZero(nloc, nloc);
    const int m = weights ? nloc : 0;
    for (auto& P1 : P) P1.setZero(m, m);
    Q.setZero(m, m);
}

void Blocks::add_scaled(const Blocks& o, double c) {
    if (S.size() == 0) {
        S = c * o.S;
        for (int x = 0; x < 3; ++x) P[x] = c * o.P[x];
        Q = c * o.Q;
        return;
    }
    S += c * o.S;
    if (o.has_weights()) {
        for (int x = 0; x < 3; ++x) P[x] += c * o.P[x];
        Q += c * o.Q;
    }
}

void Blocks::apply(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y) const {
    y.leftCols<3>().noalias() += S * x.leftCols<3>();
    if (!has_weights()) return;
    for (int c = 0; c < 3; ++c) {
        y.col(c).noalias() += P[c] * x.col(3);
        y.col(3).noalias() += P[c].transpose() * x.col(c);
    }
    y.col(3).noalias() += Q * x.col(3);
}

namespace {

void symmetrize(Eigen::MatrixXd& A) {  // copy the lower triangle up
    for (Eigen::Index j = 1; j < A.cols(); ++j)
        for (Eigen::Index i = 0; i < j; ++i) A(i, j) = A(j, i);
}

// Σ_t a_t a_tᵀ etc. from column stacks: the GEMMs where the time goes.
void accumulate(const Eigen::MatrixXd& Rm, const Eigen::MatrixXd* Wm, bool weights, Blocks& B) {
    const int n = int(Rm.rows());
    B.set_zero(n, weights);
    B.S.selfadjointView<Eigen::Lower>().rankUpdate(Rm);
    symmetrize(B.S);
    if (!weights) return;
    for (int x = 0; x < 3; ++x) {
        B.P[x].noalias() = Rm * Wm[x].transpose();
        B.Q.selfadjointView<Eigen::Lower>().rankUpdate(Wm[x]);
    }
    symmetrize(B.Q);
}

struct Stack {
    Eigen::MatrixXd R, W[3];
    int col = 0;
    void resize(int n, int T, bool weights) {
        R.resize(n, T);
        if (weights)
            for (auto& w : W) w.resize(n, T);
        col = 0;
    }
    void push(const LocalJacobian& J, int term, double scale, bool weights) {
        R.col(col) = scale * J.R.col(term);
        if (weights)
            for (int x = 0; x < 3; ++x) W[x].col(col) = scale * J.Wc.col(3 * term + x);
        ++col;
    }
    void shrink() {
        R.conservativeResize(Eigen::NoChange, col);
        if (W[0].size())
            for (auto& w : W) w.conservativeResize(Eigen::NoChange, col);
    }
};

double density(const Element& el, const Material& m, int dim, int q, int kind) {
    return el.density.size() ? el.density(q, kind) : m.value(dim, kind);
}

}  // namespace

void element_matrices(const Model& model, const Element& el, const Eigen::VectorXd& p,
                      const Material& mat, const ElementRequest& req, ElementResult& out) {
    const int D = model.dim();
    const int n = model.nloc();
    const int nqp = el.nqp();
    const int nt = deriv_table(D).count(2);
    const bool wts = req.weights;
    const bool uniform = el.density.size() == 0;
    out.damping_scales_mass = uniform && req.mass && mat.mu > 0;
    out.damping_scale = out.damping_scales_mass ? mat.gamma / mat.mu : 0.0;
    const bool need_d = req.damping && !out.damping_scales_mass;

    Stack sm, sd, sk;
    if (req.mass) sm.resize(n, nqp, wts);
    if (need_d) sd.resize(n, nqp, wts);
    if (req.stiffness) sk.resize(n, nqp * (nt - 1), wts);
    if (req.s_prev) out.cross.setZero(n, 4);
    if (req.force || req.pressure != 0.0) out.force.setZero(n, 4);
    out.s_now.resize(nqp, 3);

    LocalJacobian J;
    const int order = req.stiffness ? 2 : (req.pressure != 0.0 ? 1 : 0);
    for (int q = 0; q < nqp; ++q) {
        const double w = el.qw[q];
        model.local_jacobian(el.basis[size_t(q)], p, order, J);
        out.s_now.row(q) = J.s.row(0);
        if (w == 0.0) continue;
        const double mu = density(el, mat, D, q, 0);
        if (req.mass) sm.push(J, 0, std::sqrt(w * mu), wts);
        if (need_d) sd.push(J, 0, std::sqrt(w * density(el, mat, D, q, 1)), wts);
        if (req.stiffness)
            for (int k = 1; k < nt; ++k) {
                double c = density(el, mat, D, q, k + 1);
                if (c > 0) sk.push(J, k, std::sqrt(w * c), wts);
            }
        auto add_load = [&](Eigen::MatrixXd& acc, const Eigen::Vector3d& f, double scale) {
            acc.leftCols<3>().noalias() += (scale * J.R.col(0)) * f.transpose();
            if (wts)
                for (int x = 0; x < 3; ++x) acc.col(3) += (scale * f[x]) * J.Wc.col(x);
        };
        if (req.s_prev) add_load(out.cross, req.s_prev->row(q).transpose(), w * mu);
        if (req.force) add_load(out.force, *req.force, w);
        if (req.pressure != 0.0 && D == 2) {
            Eigen::Vector3d su = J.s.row(1), sv = J.s.row(2);
            add_load(out.force, su.cross(sv), w * req.pressure);
        }
    }
    if (req.mass) {
        sm.shrink();
        accumulate(sm.R, sm.W, wts, out.M);
    }
    if (need_d) {
        sd.shrink();
        accumulate(sd.R, sd.W, wts, out.D);
    }
    if (req.stiffness) {
        sk.shrink();
        accumulate(sk.R, sk.W, wts, out.K);
    }
}

}  // namespace dnurbs
