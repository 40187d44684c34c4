// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/springs.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

// c J_0ᵀ J_0 at one point in structured form (a one-column "stack").
void add_point(const LocalJacobian& J, double c, bool weights, Blocks& B) {
    const int n = J.nloc();
    if (B.S.size() == 0) B.set_zero(n, weights);
    B.S.noalias() += c * J.R.col(0) * J.R.col(0).transpose();
    if (!weights) return;
    for (int x = 0; x < 3; ++x) {
        B.P[x].noalias() += c * J.R.col(0) * J.Wc.col(x).transpose();
        B.Q.noalias() += c * J.Wc.col(x) * J.Wc.col(x).transpose();
    }
}

void add_point_load(const LocalJacobian& J, double c, const Eigen::Vector3d& d, bool weights,
                    Eigen::MatrixXd& load) {
    if (load.size() == 0) load.setZero(J.nloc(), 4);
    load.leftCols<3>().noalias() += (c * J.R.col(0)) * d.transpose();
    if (weights)
        for (int x = 0; x < 3; ++x) load.col(3) += (c * d[x]) * J.Wc.col(x);
}

bool in_domain(const KnotVector& kv, double u) {
    if (kv.periodic()) return std::isfinite(u);
    const double a = kv.domain_start(), b = kv.domain_end(), tol = 1e-12 * (b - a);
    return u >= a - tol && u <= b + tol;
}

}  // namespace

void validate_spring(const std::vector<Patch>& patches, const Spring& s) {
    require(s.patch >= 0 && s.patch < int(patches.size()), "spring: model index out of range");
    const Model& m = patches[size_t(s.patch)].model;
    for (int d = 0; d < m.dim(); ++d)
        require(in_domain(m.basis(d), s.params[d]),
                "spring: parameter " + std::to_string(s.params[d]) + " lies outside the domain [" +
                    std::to_string(m.basis(d).domain_start()) + ", " + std::to_string(m.basis(d).domain_end()) + "]");
    require(s.target.allFinite(), "spring: target is not finite");
    require(std::isfinite(s.stiffness) && s.stiffness >= 0, "spring: stiffness must be finite and >= 0");
    require(std::isfinite(s.spread) && s.spread >= 0, "spring: spread must be finite and >= 0");
}

std::vector<SpringTerm> spring_terms(const std::vector<Patch>& patches, const std::vector<Spring>& springs,
                                     const Eigen::VectorXd& p, bool weights) {
    std::vector<SpringTerm> out;
    LocalJacobian J;
    for (const Spring& s : springs) {
        if (!s.alive || s.stiffness == 0.0) continue;
        const Patch& patch = patches[size_t(s.patch)];
        const Model& m = patch.model;
        const Eigen::VectorXd pk = p.segment(patch.offset, m.ndof());
        if (s.spread == 0.0) {
            PointBasis b;
            m.point_basis(s.params, b);
            m.local_jacobian(b, pk, 0, J);
            SpringTerm t;
            t.patch = s.patch;
            t.cp = J.cp;
            add_point(J, s.stiffness, weights, t.B);
            add_point_load(J, s.stiffness, s.target, weights, t.load);
            t.energy_const = 0.5 * s.stiffness * s.target.squaredNorm();
            out.push_back(std::move(t));
            continue;
        }
        // Gaussian kernel of unit integral over the parameter space, cut at 4σ.
        const int D = m.dim();
        const double sigma = s.spread, reach = 4.0 * sigma;
        const double norm = 1.0 / std::pow(std::sqrt(2.0 * M_PI) * sigma, D);
        for (const Element& el : patch.elements.elements()) {
            bool near = true;
            for (int d = 0; d < D; ++d) {
                // Periodic directions: distance to the nearest image of the centre.
                const KnotVector& kv = m.basis(d);
                double c = s.params[d];
                if (kv.periodic()) {
                    const double T = kv.domain_end() - kv.domain_start();
                    const double mid = 0.5 * (el.lo[d] + el.hi[d]);
                    c += T * std::round((mid - c) / T);
                }
                if (el.hi[d] < c - reach || el.lo[d] > c + reach) near = false;
            }
            if (!near) continue;
            SpringTerm t;
            t.patch = s.patch;
            t.cp = el.cp;
            for (int q = 0; q < el.nqp(); ++q) {
                double r2 = 0;
                for (int d = 0; d < D; ++d) {
                    const KnotVector& kv = m.basis(d);
                    double du = el.qp(q, d) - s.params[d];
                    if (kv.periodic()) {
                        const double T = kv.domain_end() - kv.domain_start();
                        du -= T * std::round(du / T);
                    }
                    r2 += du * du;
                }
                const double g = norm * std::exp(-0.5 * r2 / (sigma * sigma)) * el.qw[q];
                if (g < 1e-300) continue;
                m.local_jacobian(el.basis[size_t(q)], pk, 0, J);
                add_point(J, s.stiffness * g, weights, t.B);
                add_point_load(J, s.stiffness * g, s.target, weights, t.load);
                t.energy_const += 0.5 * s.stiffness * g * s.target.squaredNorm();
            }
            if (t.B.S.size()) out.push_back(std::move(t));
        }
    }
    return out;
}

namespace {
Eigen::MatrixXd gather_term(const SpringTerm& t, const Patch& patch, const Eigen::VectorXd& x) {
    Eigen::MatrixXd xl(Eigen::Index(t.cp.size()), 4);
    for (size_t i = 0; i < t.cp.size(); ++i) xl.row(Eigen::Index(i)) = x.segment<4>(patch.offset + 4 * t.cp[i]).transpose();
    return xl;
}
}  // namespace

void apply_springs(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                   const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    for (const SpringTerm& t : terms) {
        const Patch& patch = patches[size_t(t.patch)];
        Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(t.cp.size()), 4);
        t.B.apply(gather_term(t, patch, x), yl);
        for (size_t i = 0; i < t.cp.size(); ++i) y.segment<4>(patch.offset + 4 * t.cp[i]) += c * yl.row(Eigen::Index(i)).transpose();
    }
}

void add_spring_loads(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                      Eigen::VectorXd& f) {
    for (const SpringTerm& t : terms) {
        const Patch& patch = patches[size_t(t.patch)];
        for (size_t i = 0; i < t.cp.size(); ++i) f.segment<4>(patch.offset + 4 * t.cp[i]) += c * t.load.row(Eigen::Index(i)).transpose();
    }
}

void add_spring_diagonal(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                         Eigen::VectorXd& d) {
    for (const SpringTerm& t : terms) {
        const Patch& patch = patches[size_t(t.patch)];
        for (size_t i = 0; i < t.cp.size(); ++i) {
            const int g = patch.offset + 4 * t.cp[i];
            for (int x = 0; x < 3; ++x) d[g + x] += c * t.B.S(Eigen::Index(i), Eigen::Index(i));
            if (t.B.has_weights()) d[g + 3] += c * t.B.Q(Eigen::Index(i), Eigen::Index(i));
        }
    }
}

void add_spring_triplets(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                         std::vector<Eigen::Triplet<double>>& trip) {
    for (const SpringTerm& t : terms) {
        const Patch& patch = patches[size_t(t.patch)];
        const int n = int(t.cp.size());
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const int gi = patch.offset + 4 * t.cp[size_t(i)], gj = patch.offset + 4 * t.cp[size_t(j)];
                for (int x = 0; x < 3; ++x) trip.emplace_back(gi + x, gj + x, c * t.B.S(i, j));
                if (!t.B.has_weights()) continue;
                for (int x = 0; x < 3; ++x) {
                    trip.emplace_back(gi + x, gj + 3, c * t.B.P[x](i, j));
                    trip.emplace_back(gj + 3, gi + x, c * t.B.P[x](i, j));
                }
                trip.emplace_back(gi + 3, gj + 3, c * t.B.Q(i, j));
            }
    }
}

double spring_energy(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches,
                     const Eigen::VectorXd& p) {
    double e = 0;
    for (const SpringTerm& t : terms) {
        const Patch& patch = patches[size_t(t.patch)];
        Eigen::MatrixXd pl = gather_term(t, patch, p);
        Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(pl.rows(), 4);
        t.B.apply(pl, yl);
        e += 0.5 * (pl.array() * yl.array()).sum() - (pl.array() * t.load.array()).sum() + t.energy_const;
    }
    return e;
}

}  // namespace dnurbs
