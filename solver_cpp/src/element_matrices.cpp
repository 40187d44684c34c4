// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/element_matrices.hpp"

#include <cmath>
#include <vector>

#include "dnurbs/gram_kernel.hpp"

namespace dnurbs {

void Blocks::set_zero(int nloc, bool weights) {
    S.setZero(nloc, nloc);
    const int m = weights ? nloc : 0;
    for (auto& P1 : P) P1.setZero(m, m);
    Q.setZero(m, m);
}

void Blocks::apply(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y, double scale) const {
    if (scale == 0.0 || S.size() == 0) return;
    // Small products: lazy evaluation avoids the GEMM machinery's overhead.
    y.leftCols<3>().noalias() += scale * S.lazyProduct(x.leftCols<3>());
    if (!has_weights()) return;
    for (int c = 0; c < 3; ++c) {
        y.col(c).noalias() += scale * P[c].lazyProduct(x.col(3));
        y.col(3).noalias() += scale * P[c].transpose().lazyProduct(x.col(c));
    }
    y.col(3).noalias() += scale * Q.lazyProduct(x.col(3));
}

void Blocks::assign_combination(const Blocks* const* terms, const double* coeffs, int count, int nloc, bool weights) {
    const int m = weights ? nloc : 0;
    if (S.rows() != nloc) S.resize(nloc, nloc);
    for (auto& P1 : P)
        if (P1.rows() != m) P1.resize(m, m);
    if (Q.rows() != m) Q.resize(m, m);
    S.setZero();
    for (auto& P1 : P) P1.setZero();
    Q.setZero();
    for (int t = 0; t < count; ++t) {
        const Blocks& B = *terms[t];
        const double c = coeffs[t];
        if (c == 0.0 || B.S.size() == 0) continue;
        S.noalias() += c * B.S;
        if (weights && B.has_weights()) {
            for (int x = 0; x < 3; ++x) P[x].noalias() += c * B.P[x];
            Q.noalias() += c * B.Q;
        }
    }
}

namespace {

void symmetrize(Eigen::MatrixXd& A) {  // copy the lower triangle up
    for (Eigen::Index j = 1; j < A.cols(); ++j)
        for (Eigen::Index i = 0; i < j; ++i) A(i, j) = A(j, i);
}

// Column stacks of the scaled Jacobian columns, one per matrix kind; the
// matrices are their Gram products. Kept per thread and reused: at every
// step every element fills them again with the same sizes.
struct Stack {
    Eigen::MatrixXd R;  // (n, T) position columns
    Eigen::MatrixXd W;  // (3n, T) weight columns, rows x n .. x n + n - 1 for coordinate x
    Eigen::MatrixXd PT; // (3n, n) product W Rᵀ: the three P blocks transposed
    int col = 0;
    void reset(int n, int T, bool weights) {
        if (R.rows() != n || R.cols() < T) R.resize(n, T);
        if (weights && (W.rows() != 3 * n || W.cols() < T)) W.resize(3 * n, T);
        col = 0;
    }
    void push(const LocalJacobian& J, int term, double scale, bool weights) {
        const int n = int(R.rows());
        R.col(col) = scale * J.R.col(term);
        if (weights)
            for (int x = 0; x < 3; ++x) W.block(x * n, col, n, 1) = scale * J.Wc.col(3 * term + x);
        ++col;
    }
};

// S = R Rᵀ, P[x] = R W_xᵀ, Q = Σ_x W_x W_xᵀ: the GEMMs where the time goes
// (the three P blocks as one product).
void accumulate(Stack& st, bool weights, Blocks& B) {
    const int n = int(st.R.rows()), T = st.col;
    const auto R = st.R.leftCols(T);
    B.S.setZero(n, n);
    B.S.selfadjointView<Eigen::Lower>().rankUpdate(R);
    symmetrize(B.S);
    if (!weights) {
        for (auto& P1 : B.P) P1.resize(0, 0);
        B.Q.resize(0, 0);
        return;
    }
    st.PT.noalias() = st.W.leftCols(T) * R.transpose();
    B.Q.setZero(n, n);
    for (int x = 0; x < 3; ++x) {
        B.P[x] = st.PT.middleRows(x * n, n).transpose();
        B.Q.selfadjointView<Eigen::Lower>().rankUpdate(st.W.block(x * n, 0, n, T));
    }
    symmetrize(B.Q);
}

// The same sums for the common local sizes, straight from the Jacobians of
// all quadrature points (kept per thread): columns by pointer and weight.
struct Columns {
    std::vector<const double*> r, w, wx;  // (T) position columns (n), weight columns (3n), one x block
    std::vector<double> c;                // (T) quadrature weight x density
    void clear() { r.clear(), w.clear(), c.clear(); }
    void push(const LocalJacobian& J, int term, double cw, bool weights) {
        const int n = int(J.R.rows());
        r.push_back(J.R.data() + term * n);
        if (weights) w.push_back(J.Wc.data() + 3 * term * n);
        c.push_back(cw);
    }
};

template <int N>
void accumulate_columns(Columns& col, bool weights, Blocks& B) {
    const int T = int(col.c.size());
    B.S.setZero(N, N);
    weighted_gram_lower<N>(col.r.data(), col.c.data(), T, B.S.data());
    symmetrize_from_lower<N>(B.S.data());
    if (!weights) {
        for (auto& P1 : B.P) P1.resize(0, 0);
        B.Q.resize(0, 0);
        return;
    }
    B.Q.setZero(N, N);
    col.wx.resize(size_t(T));
    for (int x = 0; x < 3; ++x) {
        for (int t = 0; t < T; ++t) col.wx[size_t(t)] = col.w[size_t(t)] + x * N;
        B.P[x].setZero(N, N);
        weighted_gram<N>(col.r.data(), col.wx.data(), col.c.data(), T, B.P[x].data());
        weighted_gram_lower<N>(col.wx.data(), col.c.data(), T, B.Q.data());
    }
    symmetrize_from_lower<N>(B.Q.data());
}

// Local sizes with a compiled kernel: bicubic and biquadratic surfaces,
// cubic curves and bilinear surfaces, biquintic surfaces (rounding blends).
bool columns_kernel(int n) { return n == 16 || n == 9 || n == 4 || n == 36; }

void accumulate_columns(Columns& col, int n, bool weights, Blocks& B) {
    switch (n) {
        case 16: return accumulate_columns<16>(col, weights, B);
        case 9: return accumulate_columns<9>(col, weights, B);
        case 4: return accumulate_columns<4>(col, weights, B);
        case 36: return accumulate_columns<36>(col, weights, B);
    }
}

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

    thread_local Stack sm, sd, sk;
    thread_local Columns cm, cd, ck;
    thread_local std::vector<LocalJacobian> Js;
    const bool kernel = columns_kernel(n);
    // One Jacobian per quadrature point: the kernel reads their columns in place.
    if (Js.size() < size_t(nqp)) Js.resize(size_t(nqp));
    if (kernel) {
        cm.clear(), cd.clear(), ck.clear();
    } else {
        if (req.mass) sm.reset(n, nqp, wts);
        if (need_d) sd.reset(n, nqp, wts);
        if (req.stiffness) sk.reset(n, nqp * (nt - 1), wts);
    }
    // `out` may hold an earlier state's results (buffers reused): clear what
    // this request does not produce.
    if (req.s_prev) out.cross.setZero(n, 4); else out.cross.resize(0, 0);
    if (req.force || req.pressure != 0.0) out.force.setZero(n, 4); else out.force.resize(0, 0);
    out.s_now.resize(nqp, 3);

    const int order = req.stiffness ? 2 : (req.pressure != 0.0 ? 1 : 0);
    for (int q = 0; q < nqp; ++q) {
        const double w = el.qw[q];
        LocalJacobian& J = Js[size_t(q)];
        model.local_jacobian(el.basis[size_t(q)], p, order, J);
        out.s_now.row(q) = J.s.row(0);
        if (w == 0.0) continue;
        const double mu = density(el, mat, D, q, 0);
        // Kernel columns carry w·c; stacked columns are scaled by its root.
        auto take = [&](Stack& st, Columns& cols, int term, double wc) {
            if (kernel)
                cols.push(J, term, wc, wts);
            else
                st.push(J, term, std::sqrt(wc), wts);
        };
        if (req.mass) take(sm, cm, 0, w * mu);
        if (need_d) take(sd, cd, 0, w * density(el, mat, D, q, 1));
        if (req.stiffness)
            for (int k = 1; k < nt; ++k) {
                double c = density(el, mat, D, q, k + 1);
                if (c > 0) take(sk, ck, k, w * c);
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
    if (kernel) {
        if (req.mass) accumulate_columns(cm, n, wts, out.M);
        if (need_d) accumulate_columns(cd, n, wts, out.D);
        if (req.stiffness) accumulate_columns(ck, n, wts, out.K);
        return;
    }
    if (req.mass) accumulate(sm, wts, out.M);
    if (need_d) accumulate(sd, wts, out.D);
    if (req.stiffness) accumulate(sk, wts, out.K);
}

}  // namespace dnurbs
