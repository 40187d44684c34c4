// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

struct UnionFind {
    std::vector<int> parent;
    explicit UnionFind(int n) : parent(size_t(n)) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
        return x;
    }
    void join(int a, int b) { parent[size_t(find(a))] = find(b); }
};

const Patch& patch_of(const std::vector<Patch>& patches, const GeometricConstraint& g) {
    require(g.patch >= 0 && g.patch < int(patches.size()), "constraint: model index out of range");
    return patches[size_t(g.patch)];
}

void local_at(const Patch& patch, const Eigen::VectorXd& p, const GeometricConstraint& g, int order,
              LocalJacobian& J) {
    PointBasis b;
    patch.model.point_basis(g.params, b);
    J.cp.clear();
    patch.model.local_jacobian(b, p.segment(patch.offset, patch.model.ndof()), order, J);
}

}  // namespace

int Constraints::add_label(const std::string& text) {
    labels_.push_back(text);
    return int(labels_.size()) - 1;
}

std::vector<LinearRow> Constraints::frozen_rows(const std::vector<Patch>& patches, const Eigen::VectorXd& p,
                                                const GeometricConstraint& g) {
    const Patch& patch = patch_of(patches, g);
    LocalJacobian J;
    std::vector<LinearRow> rows;
    if (g.kind == GeometricConstraint::Point) {
        local_at(patch, p, g, 0, J);
        for (int x = 0; x < 3; ++x) {
            LinearRow r;
            for (int i = 0; i < J.nloc(); ++i) r.entries.emplace_back(patch.offset + 4 * J.cp[size_t(i)] + x, J.R(i, 0));
            r.b = -g.vector[x];
            r.label = g.label;
            rows.push_back(std::move(r));
        }
    } else {
        require(patch.model.dim() == 2, "normal constraint: only surfaces have normals");
        require(g.vector.norm() > 0, "normal constraint: the normal must not be zero");
        const Eigen::Vector3d n = g.vector.normalized();
        local_at(patch, p, g, 1, J);
        for (int t = 1; t <= 2; ++t) {
            LinearRow r;
            for (int i = 0; i < J.nloc(); ++i)
                for (int x = 0; x < 3; ++x)
                    r.entries.emplace_back(patch.offset + 4 * J.cp[size_t(i)] + x, J.R(i, t) * n[x]);
            r.label = g.label;
            rows.push_back(std::move(r));
        }
    }
    return rows;
}

void Constraints::evaluate(const std::vector<Patch>& patches, const Eigen::VectorXd& p,
                           const GeometricConstraint& g, Eigen::VectorXd& C, std::vector<LinearRow>& Cp,
                           bool positions_only) {
    const Patch& patch = patch_of(patches, g);
    LocalJacobian J;
    Cp.clear();
    auto row_of = [&](int term, const Eigen::Vector3d& dir) {
        LinearRow r;
        for (int i = 0; i < J.nloc(); ++i) {
            const int base = patch.offset + 4 * J.cp[size_t(i)];
            for (int x = 0; x < 3; ++x) r.entries.emplace_back(base + x, J.R(i, term) * dir[x]);
            if (!positions_only) r.entries.emplace_back(base + 3, J.Wc.block<1, 3>(i, 3 * term).dot(dir));
        }
        r.label = g.label;
        return r;
    };
    if (g.kind == GeometricConstraint::Point) {
        local_at(patch, p, g, 0, J);
        C = J.s.row(0).transpose() - g.vector;
        for (int x = 0; x < 3; ++x) Cp.push_back(row_of(0, Eigen::Vector3d::Unit(x)));
    } else {
        const Eigen::Vector3d n = g.vector.normalized();
        local_at(patch, p, g, 1, J);
        C.resize(2);
        C[0] = J.s.row(1).dot(n);
        C[1] = J.s.row(2).dot(n);
        Cp.push_back(row_of(1, n));
        Cp.push_back(row_of(2, n));
    }
}

Reduction Constraints::reduce(int N, const std::vector<LinearRow>& input, bool least_squares) const {
    // Normalize rows so that one rank threshold fits every kind of constraint.
    std::vector<LinearRow> rows;
    for (const LinearRow& r0 : input) {
        std::map<int, double> merged;
        for (const auto& [col, a] : r0.entries) {
            require(col >= 0 && col < N, "constraint: coordinate index " + std::to_string(col) + " out of range");
            require(std::isfinite(a), "constraint " + label(r0.label) + ": coefficient is not finite");
            merged[col] += a;
        }
        require(std::isfinite(r0.b), "constraint " + label(r0.label) + ": right-hand side is not finite");
        double norm = 0;
        for (const auto& kv : merged) norm += kv.second * kv.second;
        norm = std::sqrt(norm);
        if (norm == 0.0) {
            require(r0.b == 0.0 || least_squares, "constraint " + label(r0.label) + " has no coefficients but asks " +
                                                      std::to_string(r0.b) + " = 0");
            continue;
        }
        LinearRow r;
        r.label = r0.label;
        r.b = r0.b / norm;
        for (const auto& kv : merged)
            if (kv.second != 0.0) r.entries.emplace_back(kv.first, kv.second / norm);
        rows.push_back(std::move(r));
    }

    UnionFind uf(N);
    for (const LinearRow& r : rows)
        for (size_t k = 1; k < r.entries.size(); ++k) uf.join(r.entries[0].first, r.entries[k].first);
    std::map<int, std::vector<int>> clusters;  // root -> row indices
    for (size_t i = 0; i < rows.size(); ++i) clusters[uf.find(rows[i].entries[0].first)].push_back(int(i));

    Reduction red;
    std::vector<char> dependent(size_t(N), 0);
    struct DepRow { int dof; std::vector<std::pair<int, double>> on_free; double offset; };
    std::vector<DepRow> deps;
    std::vector<std::string> bad;

    for (const auto& [root, rix] : clusters) {
        std::vector<int> cols;
        for (int i : rix)
            for (const auto& e : rows[size_t(i)].entries) cols.push_back(e.first);
        std::sort(cols.begin(), cols.end());
        cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
        std::map<int, int> where;
        for (size_t j = 0; j < cols.size(); ++j) where[cols[j]] = int(j);
        const int m = int(rix.size()), n = int(cols.size());
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
        Eigen::VectorXd b(m);
        double scale = 1.0;
        for (int i = 0; i < m; ++i) {
            const LinearRow& r = rows[size_t(rix[size_t(i)])];
            for (const auto& e : r.entries) A(i, where[e.first]) = e.second;
            b[i] = r.b;
            scale = std::max(scale, std::abs(r.b));
        }
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
        qr.setThreshold(1e-10);
        const int rank = int(qr.rank());
        red.redundant += m - rank;
        Eigen::VectorXd Qtb = qr.householderQ().transpose() * b;
        const Eigen::MatrixXd R = qr.matrixR().topRows(rank).template triangularView<Eigen::Upper>();
        const auto perm = qr.colsPermutation().indices();
        const Eigen::MatrixXd R11 = R.leftCols(rank);
        const Eigen::MatrixXd R12 = R.rightCols(n - rank);
        const auto tri = R11.triangularView<Eigen::Upper>();
        Eigen::MatrixXd T = -tri.solve(R12);                 // y_d = T y_f + t
        Eigen::VectorXd t = -tri.solve(Qtb.head(rank));
        // Residual of the least-squares solution (free coordinates at zero).
        Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
        for (int k = 0; k < rank; ++k) x0[perm[k]] = t[k];
        Eigen::VectorXd res = A * x0 + b;
        const double tol = 1e-9 * scale;
        for (int i = 0; i < m; ++i) {
            red.residual = std::max(red.residual, std::abs(res[i]));
            if (std::abs(res[i]) > tol) {
                const int lab = rows[size_t(rix[size_t(i)])].label;
                if (std::find(red.violated.begin(), red.violated.end(), lab) == red.violated.end()) {
                    red.violated.push_back(lab);
                    bad.push_back(label(lab));
                }
            }
        }
        for (int k = 0; k < rank; ++k) {
            DepRow d;
            d.dof = cols[size_t(perm[k])];
            d.offset = t[k];
            for (int j = 0; j < n - rank; ++j)
                if (T(k, j) != 0.0) d.on_free.emplace_back(cols[size_t(perm[rank + j])], T(k, j));
            dependent[size_t(d.dof)] = 1;
            deps.push_back(std::move(d));
        }
    }
    if (!bad.empty() && !least_squares) {
        std::ostringstream os;
        os << "inconsistent constraints: ";
        for (size_t i = 0; i < bad.size() && i < 8; ++i) os << (i ? "; " : "") << bad[i];
        if (bad.size() > 8) os << "; and " << bad.size() - 8 << " more";
        os << " cannot all hold (residual " << red.residual << ")";
        throw InvalidArgument(os.str());
    }

    std::vector<int> column(size_t(N), -1);
    for (int i = 0; i < N; ++i)
        if (!dependent[size_t(i)]) {
            column[size_t(i)] = int(red.free_dofs.size());
            red.free_dofs.push_back(i);
        }
    std::vector<Eigen::Triplet<double>> trip;
    for (int f : red.free_dofs) trip.emplace_back(f, column[size_t(f)], 1.0);
    red.q0 = Eigen::VectorXd::Zero(N);
    for (const DepRow& d : deps) {
        red.q0[d.dof] = d.offset;
        for (const auto& [f, c] : d.on_free) trip.emplace_back(d.dof, column[size_t(f)], c);
    }
    red.G.resize(N, int(red.free_dofs.size()));
    red.G.setFromTriplets(trip.begin(), trip.end());
    red.G.makeCompressed();
    return red;
}

}  // namespace dnurbs
