// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/simulation.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dnurbs/cg.hpp"
#include "dnurbs/energy.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/reduce.hpp"

namespace dnurbs {

Scheme parse_scheme(const std::string& name) {
    if (name == "implicit") return Scheme::Implicit;
    if (name == "explicit") return Scheme::Explicit;
    if (name == "first_order") return Scheme::FirstOrder;
    throw InvalidArgument("scheme: unknown scheme '" + name + "' (use 'implicit', 'explicit' or 'first_order')");
}

Simulation::Simulation(std::vector<Patch> patches, const Constraints& constraints, const Settings& settings)
    : patches_(std::move(patches)), constraints_(constraints), set_(settings) {
    set_dt(settings.dt);
    set_cg(settings.cg_max_iterations, settings.cg_tolerance);
    physics_ = std::make_unique<Physics>(patches_, set_.frozen);
    ndof_ = physics_->ndof();
    set_threads(settings.threads);
    p_.resize(ndof_);
    for (const Patch& patch : patches_) p_.segment(patch.offset, patch.model.ndof()) = patch.model.p();
    w0_.resize(ndof_ / 4);
    for (int i = 0; i < ndof_ / 4; ++i) w0_[i] = p_[4 * i + 3];
    require(std::isfinite(settings.weight_min) && settings.weight_min >= 0, "weight_min: must be >= 0");
    require(std::isfinite(settings.weight_penalty) && settings.weight_penalty >= 0, "weight_penalty: must be >= 0");
    weight_min_ = settings.weight_min > 0 ? settings.weight_min : 1e-2 * w0_.minCoeff();
    set_baumgarte(settings.baumgarte_a, settings.baumgarte_b);
    reduce_constraints();
    if (set_.scheme == Scheme::Explicit)
        for (const Patch& patch : patches_)
            require(patch.material.mu > 0, "scheme: the explicit scheme needs a positive mass");
}

void Simulation::set_dt(double dt) {
    require(std::isfinite(dt) && dt > 0, "dt: the time step must be positive and finite");
    set_.dt = dt;
}

void Simulation::set_cg(int max_iterations, double tolerance) {
    require(max_iterations >= 1, "cg_max_iterations: must be at least 1");
    require(std::isfinite(tolerance) && tolerance > 0 && tolerance < 1, "cg_tolerance: must lie in (0, 1)");
    set_.cg_max_iterations = max_iterations;
    set_.cg_tolerance = tolerance;
}

void Simulation::set_threads(int n) {
    set_.threads = n;
    physics_->set_threads(n);
}

void Simulation::set_baumgarte(double a, double b) {
    require(std::isfinite(a) && a >= 0, "baumgarte: a must be >= 0");
    require(std::isfinite(b), "baumgarte: b must be finite");
    set_.baumgarte_a = a;
    set_.baumgarte_b = b;
}

double Simulation::baumgarte_a() const { return set_.baumgarte_a > 0 ? set_.baumgarte_a : 1.0 / (5.0 * set_.dt); }

void Simulation::set_material(int k, const Material& m) {
    require(k >= 0 && k < int(patches_.size()), "material: model index out of range");
    m.validate(patches_[size_t(k)].model.dim());
    require(set_.scheme != Scheme::Explicit || m.mu > 0, "material: the explicit scheme needs a positive mass");
    patches_[size_t(k)].material = m;
    // Matrices depend on the material: rebuild (history restarts at rest).
    physics_ = std::make_unique<Physics>(patches_, set_.frozen);
    physics_->set_threads(set_.threads);
    fresh_ = true;
}

void Simulation::reduce_constraints() {
    std::vector<LinearRow> rows = linear_rows(patches_, constraints_, p_, set_.frozen, nonlinear_);
    red_ = constraints_.reduce(ndof_, rows, set_.least_squares);
    set_p(p_);
}

Eigen::VectorXd Simulation::q_of(const Eigen::VectorXd& p) const {
    Eigen::VectorXd q(Eigen::Index(red_.free_dofs.size()));
    for (size_t j = 0; j < red_.free_dofs.size(); ++j) q[Eigen::Index(j)] = p[red_.free_dofs[j]];
    return q;
}

Eigen::VectorXd Simulation::p_of(const Eigen::VectorXd& q) const { return red_.G * q + red_.q0; }

void Simulation::set_p(const Eigen::VectorXd& p) {
    require(p.size() == ndof_, "p: expected " + std::to_string(ndof_) + " coordinates, got " + std::to_string(p.size()));
    require(p.allFinite(), "p: coordinates must be finite");
    for (int i = 0; i < ndof_ / 4; ++i) require(p[4 * i + 3] > 0, "p: weights must be positive");
    p_ = p_of(q_of(p));
    p_prev_ = p_;
    fresh_ = true;
    C_prev_.resize(0);
    physics_->reset_history();
}

Model Simulation::model(int k) const {
    require(k >= 0 && k < int(patches_.size()), "model: index out of range");
    const Patch& patch = patches_[size_t(k)];
    Model m = patch.model;
    m.set_p(p_.segment(patch.offset, patch.model.ndof()));
    return m;
}

int Simulation::add_spring(const Spring& s) {
    validate_spring(patches_, s);
    springs_.push_back(s);
    return int(springs_.size()) - 1;
}

const Spring& Simulation::spring(int h) const {
    require(h >= 0 && h < int(springs_.size()) && springs_[size_t(h)].alive, "spring: unknown handle " + std::to_string(h));
    return springs_[size_t(h)];
}

void Simulation::move_spring(int h, const Eigen::Vector3d* target, const double* params) {
    Spring s = spring(h);
    if (target) s.target = *target;
    if (params)
        for (int d = 0; d < patches_[size_t(s.patch)].model.dim(); ++d) s.params[d] = params[d];
    validate_spring(patches_, s);
    springs_[size_t(h)] = s;
}

void Simulation::remove_spring(int h) {
    spring(h);
    springs_[size_t(h)].alive = false;
}

void Simulation::set_force(const Eigen::Vector3d& f) {
    require(f.allFinite(), "force: must be finite");
    force_ = f;
}

void Simulation::set_pressure(double P) {
    require(std::isfinite(P), "pressure: must be finite");
    for (const Patch& patch : patches_)
        require(P == 0.0 || patch.model.dim() == 2, "pressure: only surfaces have a normal to push along");
    pressure_ = P;
}

void Simulation::refresh_physics() {
    Physics::Loads loads;
    loads.force = force_;
    loads.pressure = pressure_;
    loads.cross = !set_.frozen;
    physics_->update(p_, loads);
    terms_ = spring_terms(patches_, springs_, p_, !set_.frozen);
}

Eigen::VectorXd Simulation::loads() const {
    Eigen::VectorXd f = physics_->load();
    add_spring_loads(terms_, patches_, 1.0, f);
    return f;
}

void Simulation::project_weights(Eigen::VectorXd& q) const {
    if (set_.frozen) return;
    for (size_t j = 0; j < red_.free_dofs.size(); ++j) {
        const int dof = red_.free_dofs[j];
        if (dof % 4 == 3 && q[Eigen::Index(j)] < weight_min_) q[Eigen::Index(j)] = weight_min_;
    }
}

Eigen::VectorXd Simulation::constraint_values() const {
    Eigen::VectorXd all(0);
    for (const GeometricConstraint& g : nonlinear_) {
        Eigen::VectorXd C;
        std::vector<LinearRow> Cp;
        Constraints::evaluate(patches_, p_, g, C, Cp);
        Eigen::VectorXd next(all.size() + C.size());
        next << all, C;
        all.swap(next);
    }
    return all;
}

// Solve Gᵀ A G q = Gᵀ (r - A q0) for A = a M + b D + c (K + springs) (+ weight
// terms), optionally with the linearized nonlinear constraints Cp p = g by a
// Schur complement on their multipliers.
bool Simulation::solve_reduced(double a, double b, double c, const Eigen::VectorXd& r0, Eigen::VectorXd& q,
                               int max_iter, double tol, int& iterations, double& residual, bool with_nonlinear,
                               const Eigen::VectorXd* C_target, bool extrap) {
    physics_->combine(a, b, c, extrap);
    Eigen::VectorXd diag = physics_->combined_diagonal();
    add_spring_diagonal(terms_, patches_, c, diag);
    // Weight terms: the penalty of §5.4 (stiffness-like) and a tiny proximal
    // term that removes the null direction (0, p_w) of M, D and K (eq. 5).
    double eps_w = 0.0;
    if (!set_.frozen) {
        double s = 0;
        int n = 0;
        for (int i = 3; i < ndof_; i += 4) s += std::abs(diag[i]), ++n;
        eps_w = 1e-9 * (n ? s / n : 1.0) + 1e-300;
    }
    const double wpen = set_.frozen ? 0.0 : 2.0 * set_.weight_penalty * c;
    Eigen::VectorXd r = r0;
    if (!set_.frozen)
        for (int i = 3; i < ndof_; i += 4) {
            diag[i] += eps_w + wpen;
            r[i] += eps_w * p_[i] + wpen * w0_[i / 4];
        }
    auto A_full = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
        physics_->apply_combined(x, y);
        apply_springs(terms_, patches_, c, x, y);
        if (!set_.frozen)
            for (int i = 3; i < ndof_; i += 4) y[i] += (eps_w + wpen) * x[i];
    };
    const SparseMatrix& G = red_.G;
    Eigen::VectorXd tmp_p(ndof_), tmp_y(ndof_);
    auto A_q = [&](const Eigen::VectorXd& xq, Eigen::VectorXd& yq) {
        tmp_p.noalias() = G * xq;
        A_full(tmp_p, tmp_y);
        yq.noalias() = G.transpose() * tmp_y;
    };
    Eigen::VectorXd Aq0(ndof_);
    A_full(red_.q0, Aq0);
    const Eigen::VectorXd rhs = G.transpose() * (r - Aq0);
    Eigen::VectorXd dq = G.transpose().cwiseAbs2() * diag;
    CGReport rep = conjugate_gradients(A_q, rhs, dq, q, max_iter, tol);
    iterations = rep.iterations;
    residual = rep.residual;
    if (!with_nonlinear || nonlinear_.empty()) return true;

    // Lagrange multipliers for Cp p⁺ = g (eqs. 25–27, linearized per step).
    std::vector<LinearRow> rows;
    Eigen::VectorXd g(0);
    int k = 0;
    for (const GeometricConstraint& gc : nonlinear_) {
        Eigen::VectorXd C;
        std::vector<LinearRow> Cp;
        Constraints::evaluate(patches_, p_, gc, C, Cp);
        Eigen::VectorXd g2(g.size() + C.size());
        g2.head(g.size()) = g;
        for (int i = 0; i < C.size(); ++i) {
            double cp_dot_p = 0;
            for (const auto& e : Cp[size_t(i)].entries) cp_dot_p += e.second * p_[e.first];
            g2[g.size() + i] = (*C_target)[k + i] - C[i] + cp_dot_p;
        }
        g.swap(g2);
        k += int(C.size());
        for (auto& row : Cp) rows.push_back(std::move(row));
    }
    const int m = int(rows.size());
    Eigen::MatrixXd Cq(m, G.cols());
    Eigen::VectorXd gq(m);
    for (int i = 0; i < m; ++i) {
        Eigen::VectorXd row = Eigen::VectorXd::Zero(ndof_);
        for (const auto& e : rows[size_t(i)].entries) row[e.first] += e.second;
        Cq.row(i) = (G.transpose() * row).transpose();
        gq[i] = g[i] - row.dot(red_.q0);
    }
    Eigen::MatrixXd Z(G.cols(), m);
    for (int i = 0; i < m; ++i) {
        Eigen::VectorXd z = Eigen::VectorXd::Zero(G.cols());
        CGReport ri = conjugate_gradients(A_q, Cq.row(i).transpose(), dq, z, std::max(200, max_iter), 1e-12);
        iterations += ri.iterations;
        Z.col(i) = z;
    }
    Eigen::MatrixXd S = Cq * Z;
    Eigen::VectorXd lambda = S.completeOrthogonalDecomposition().solve(Cq * q - gq);
    q -= Z * lambda;
    return true;
}

double Simulation::step_once(StepReport& rep) {
    refresh_physics();
    const double h = set_.dt;
    const Eigen::VectorXd& pm = fresh_ ? p_ : p_prev_;
    const Eigen::VectorXd F = loads();
    Eigen::VectorXd r(ndof_), y(ndof_);
    const bool ex = set_.extrapolate;
    double a = 0, b = 0, c = 0;
    auto cross = [&]() {
        if (!set_.frozen) return physics_->cross(ex && set_.scheme == Scheme::Implicit);
        Eigen::VectorXd mp(ndof_);
        physics_->apply(1, 0, 0, pm, mp, false);
        return mp;
    };
    Eigen::VectorXd qm = q_of(pm), q = q_of(p_);
    Eigen::VectorXd guess;
    switch (set_.scheme) {
        case Scheme::Implicit: {  // eq. (29)
            a = 4, b = 2 * h, c = 4 * h * h;
            physics_->apply(8, 0, 0, p_, r, ex);
            physics_->apply(-3, 2 * h, 0, pm, y, ex);
            r += y - cross() + c * F;
            guess = 2 * q - qm;
            break;
        }
        case Scheme::Explicit: {  // eq. (47)
            a = 1;
            physics_->apply(2, -h, -h * h, p_, r, false);
            physics_->apply(0, h, 0, pm, y, false);
            r += y - cross() + h * h * F;
            y.setZero(ndof_);
            apply_springs(terms_, patches_, 1.0, p_, y);
            r -= h * h * y;
            if (!set_.frozen && set_.weight_penalty > 0)
                for (int i = 3; i < ndof_; i += 4) r[i] -= h * h * 2 * set_.weight_penalty * (p_[i] - w0_[i / 4]);
            guess = 2 * q - qm;
            break;
        }
        case Scheme::FirstOrder: {  // eq. (34)
            b = 1, c = h;
            physics_->apply(0, 1, 0, p_, r, false);
            r += h * F;
            guess = q;
            break;
        }
    }
    // Baumgarte target for the nonlinear constraints (critically damped when b = a).
    Eigen::VectorXd C_now = constraint_values(), C_target;
    if (C_now.size()) {
        const double A = baumgarte_a(), B = set_.baumgarte_b < 0 ? A : set_.baumgarte_b;
        if (C_prev_.size() != C_now.size()) C_prev_ = C_now * std::exp(A * h);  // start decaying at rate a
        if (set_.scheme == Scheme::FirstOrder)
            C_target = C_now / (1.0 + A * h);
        else
            C_target = (2 * C_now - C_prev_ + A * h * C_prev_) / (1.0 + A * h + B * B * h * h);
    }
    int its = 0;
    double res = 0;
    solve_reduced(a, b, c, r, guess, set_.cg_max_iterations, set_.cg_tolerance, its, res, C_now.size() > 0,
                  C_now.size() ? &C_target : nullptr, ex && set_.scheme == Scheme::Implicit);
    project_weights(guess);
    Eigen::VectorXd p_new = p_of(guess);
    if (!p_new.allFinite()) throw NumericalError("simulation: the state became non-finite (time step too large?)");
    p_prev_ = p_;
    p_ = p_new;
    fresh_ = false;
    C_prev_ = C_now;
    rep.cg_iterations += its;
    rep.max_cg_iterations = std::max(rep.max_cg_iterations, its);
    rep.residual = res;
    Eigen::VectorXd C_after = constraint_values();
    rep.drift = C_after.size() ? C_after.cwiseAbs().maxCoeff() : 0.0;
    rep.drift_history.push_back(rep.drift);
    return res;
}

StepReport Simulation::step(int n) {
    require(n >= 0, "step: the number of steps must be >= 0");
    StepReport rep;
    for (int i = 0; i < n; ++i) {
        step_once(rep);
        ++rep.steps;
    }
    return rep;
}

EnergyReport Simulation::energy() const {
    EnergyReport e;
    Eigen::VectorXd v = fresh_ ? Eigen::VectorXd::Zero(ndof_) : Eigen::VectorXd((p_ - p_prev_) / set_.dt);
    FieldEnergy f = field_energy(patches_, p_, v, Eigen::Vector3d::Zero(), set_.threads);
    e.kinetic = f.kinetic;
    e.potential = f.deformation;
    e.springs = spring_energy(spring_terms(patches_, springs_, p_, !set_.frozen), patches_, p_);
    if (!set_.frozen)
        for (int i = 0; i < ndof_ / 4; ++i)
            e.weight_penalty += set_.weight_penalty * std::pow(p_[4 * i + 3] - w0_[i], 2);
    return e;
}

double Simulation::total_potential() {
    FieldEnergy f = field_energy(patches_, p_, Eigen::VectorXd(), force_, set_.threads);
    EnergyReport e = energy();
    return f.deformation + e.springs + e.weight_penalty - f.work;
}

RelaxReport Simulation::relax(double tol, int max_steps) {
    require(std::isfinite(tol) && tol > 0, "relax: tol must be positive");
    require(max_steps >= 1, "relax: max_steps must be at least 1");
    RelaxReport rep = set_.frozen ? relax_frozen(tol, max_steps) : relax_dynamic(tol, max_steps);
    p_prev_ = p_;  // equilibrium at rest
    fresh_ = true;
    C_prev_.resize(0);
    physics_->reset_history();
    return rep;
}

namespace {

struct DirectSolver {
    Eigen::SimplicialLDLT<SparseMatrix> ldlt;
    bool ok = false;
    void factor(const SparseMatrix& A) {
        ldlt.compute(A);
        ok = ldlt.info() == Eigen::Success;
    }
};

// Gᵀ A G with a relative shift eps on the diagonal.
SparseMatrix reduce_matrix(const SparseMatrix& A, const SparseMatrix& G, double eps, double* scale) {
    SparseMatrix Aq = SparseMatrix(G.transpose()) * A * G;
    double s = 0;
    for (int i = 0; i < Aq.rows(); ++i) s = std::max(s, std::abs(Aq.coeff(i, i)));
    *scale = s > 0 ? s : 1.0;
    SparseMatrix I(Aq.rows(), Aq.cols());
    I.setIdentity();
    Aq += (eps * *scale) * I;
    Aq.makeCompressed();
    return Aq;
}

}  // namespace

RelaxReport Simulation::relax_frozen(double tol, int max_steps) {
    RelaxReport rep;
    refresh_physics();
    std::vector<Eigen::Triplet<double>> trip;
    add_spring_triplets(terms_, patches_, 1.0, trip);
    SparseMatrix B(ndof_, ndof_);
    B.setFromTriplets(trip.begin(), trip.end());
    const SparseMatrix A = physics_->assemble(0, 0, 1, false) + B;
    double scale = 1;
    const SparseMatrix Aq = reduce_matrix(A, red_.G, 1e-13, &scale);
    DirectSolver solver;
    solver.factor(Aq);
    if (!solver.ok) throw NumericalError("relax: the stiffness matrix could not be factored");
    double ref = 0;
    Eigen::VectorXd q = q_of(p_);
    for (int it = 0; it < std::max(max_steps, 1); ++it) {
        if (it > 0 && pressure_ != 0.0) refresh_physics();  // pressure follows the geometry
        const Eigen::VectorXd F = loads();
        const Eigen::VectorXd Ap = A * p_;
        const Eigen::VectorXd g = red_.G.transpose() * (F - Ap);
        ref = std::max({ref, (red_.G.transpose() * F).norm(), (red_.G.transpose() * Ap).norm(), 1e-300});
        rep.residual = g.norm() / ref;
        rep.steps = it;
        if (rep.residual <= tol || g.norm() == 0.0) {
            rep.converged = true;
            break;
        }
        q += solver.ldlt.solve(g);
        p_ = p_of(q);
        if (!p_.allFinite()) throw NumericalError("relax: the equilibrium is not finite");
    }
    if (!rep.converged) {
        const Eigen::VectorXd g = red_.G.transpose() * (loads() - A * p_);
        rep.residual = g.norm() / ref;
        rep.converged = rep.residual <= tol;
    }
    return rep;
}

RelaxReport Simulation::relax_dynamic(double tol, int max_steps) {
    RelaxReport rep;
    double tau = 10.0 * set_.dt;
    double ref = 0;
    const double conservative = pressure_ == 0.0;
    double Pi = total_potential();
    for (int it = 0; it < max_steps; ++it) {
        refresh_physics();
        const Eigen::VectorXd F = loads();
        Eigen::VectorXd Kp(ndof_);
        physics_->apply(0, 0, 1, p_, Kp, false);
        apply_springs(terms_, patches_, 1.0, p_, Kp);
        for (int i = 3; i < ndof_; i += 4) Kp[i] += 2 * set_.weight_penalty * (p_[i] - w0_[i / 4]);
        // Nonlinear constraints are satisfied by multipliers: measure the
        // gradient in the directions they leave free.
        Eigen::VectorXd g = red_.G.transpose() * (F - Kp);
        ref = std::max({ref, (red_.G.transpose() * F).norm(), (red_.G.transpose() * Kp).norm(), 1e-300});
        Eigen::VectorXd C = constraint_values();
        rep.drift = C.size() ? C.cwiseAbs().maxCoeff() : 0.0;
        double gn = g.norm();
        if (!nonlinear_.empty() && C.size()) {
            // Project the gradient off the constraint normals (in q space).
            std::vector<LinearRow> rows;
            for (const GeometricConstraint& gc : nonlinear_) {
                Eigen::VectorXd c1;
                std::vector<LinearRow> Cp;
                Constraints::evaluate(patches_, p_, gc, c1, Cp);
                for (auto& r : Cp) rows.push_back(std::move(r));
            }
            Eigen::MatrixXd Cq(int(rows.size()), red_.G.cols());
            for (size_t i = 0; i < rows.size(); ++i) {
                Eigen::VectorXd row = Eigen::VectorXd::Zero(ndof_);
                for (const auto& e : rows[i].entries) row[e.first] += e.second;
                Cq.row(Eigen::Index(i)) = (red_.G.transpose() * row).transpose();
            }
            Eigen::VectorXd mult = Cq.transpose().completeOrthogonalDecomposition().solve(g);
            gn = (g - Cq.transpose() * mult).norm();
        }
        rep.residual = gn / ref;
        rep.steps = it;
        const double scale_p = std::max(1.0, p_.cwiseAbs().maxCoeff());
        if (rep.residual <= tol && rep.drift <= 1e-9 * scale_p) {
            rep.converged = true;
            break;
        }
        // One first-order step (eq. 34) of length τ with a direct solve.
        Eigen::VectorXd p_save = p_;
        const Eigen::VectorXd C_target = Eigen::VectorXd::Zero(C.size());
        bool accepted = false;
        for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
            Eigen::VectorXd r(ndof_);
            physics_->apply(0, 1.0 / tau, 0, p_save, r, false);
            r += F;
            // Solve with CG at tight tolerance (matrix-free, constraints included).
            Eigen::VectorXd q = q_of(p_save);
            int its = 0;
            double res = 0;
            solve_reduced(0, 1.0 / tau, 1.0, r, q, 4000, 1e-12, its, res, !nonlinear_.empty(),
                          nonlinear_.empty() ? nullptr : &C_target, false);
            project_weights(q);
            p_ = p_of(q);
            if (!p_.allFinite()) {
                p_ = p_save;
                tau *= 0.25;
                continue;
            }
            const double Pi_new = total_potential();
            if (std::getenv("DNURBS_DEBUG")) fprintf(stderr, "relax it %d attempt %d tau %g Pi %.15g -> %.15g cg %d res %g\n", it, attempt, tau, Pi, Pi_new, its, res);
            if (!conservative || !nonlinear_.empty() || Pi_new <= Pi + 1e-12 * std::abs(Pi)) {
                accepted = true;
                Pi = Pi_new;
                tau = std::min(tau * 4.0, 1e12 * set_.dt);
            } else {
                p_ = p_save;
                tau *= 0.25;
            }
        }
        if (!accepted) break;
    }
    return rep;
}

SparseMatrix Simulation::matrix(char which) {
    std::vector<Patch> copy = patches_;
    for (Patch& patch : copy) patch.model.set_p(p_.segment(patch.offset, patch.model.ndof()));
    Physics phys(copy, set_.frozen);
    phys.update(p_, Physics::Loads());
    switch (which) {
        case 'M': return phys.assemble(1, 0, 0, false);
        case 'D': return phys.assemble(0, 1, 0, false);
        case 'K': return phys.assemble(0, 0, 1, false);
        default: throw InvalidArgument("matrix: which must be 'M', 'D' or 'K'");
    }
}

}  // namespace dnurbs
