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
    require(std::isfinite(settings.matrix_tolerance) && settings.matrix_tolerance >= 0 &&
                settings.matrix_tolerance < 1, "matrix_tolerance: must lie in [0, 1)");
    physics_->set_lazy_tolerance(settings.matrix_tolerance);
    p_.resize(ndof_);
    for (const Patch& patch : patches_) p_.segment(patch.offset, patch.model.ndof()) = patch.model.p();
    scale_ = 1.0;
    for (int i = 0; i < ndof_ / 4; ++i) scale_ = std::max(scale_, p_.segment<3>(4 * i).cwiseAbs().maxCoeff());
    w0_.resize(ndof_ / 4);
    for (int i = 0; i < ndof_ / 4; ++i) w0_[i] = p_[4 * i + 3];
    require(std::isfinite(settings.weight_min) && settings.weight_min >= 0, "weight_min: must be >= 0");
    require(std::isfinite(settings.weight_penalty) && settings.weight_penalty >= 0, "weight_penalty: must be >= 0");
    require(std::isfinite(settings.weight_inertia) && settings.weight_inertia >= 0, "weight_inertia: must be >= 0");
    weight_min_ = settings.weight_min > 0 ? settings.weight_min : 0.1 * w0_.minCoeff();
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
    rebuild_physics();
}

void Simulation::reduce_constraints() {
    base_rows_ = linear_rows(patches_, constraints_, p_, set_.frozen, nonlinear_);
    red_ = constraints_.reduce(ndof_, base_rows_, set_.least_squares);
    index_reduction();
    set_p(p_);
}

// Where each coordinate lives in q, if it is a free coordinate of its own.
void Simulation::index_reduction() {
    // Diagonal preconditioner of GᵀAG: Σ_i G_ij² A_ii, built every solve.
    G_squared_t_ = red_.G.transpose().cwiseAbs2();
    selection_.clear();
    bool select = red_.G.nonZeros() == red_.G.cols() && red_.free_dofs.size() == size_t(red_.G.cols());
    for (int j = 0; select && j < red_.G.cols(); ++j) {
        SparseMatrix::InnerIterator it(red_.G, j);
        select = it && it.row() == red_.free_dofs[size_t(j)] && it.value() == 1.0;
    }
    unselected_.clear();
    if (select) {
        selection_.assign(red_.free_dofs.begin(), red_.free_dofs.end());
        std::vector<char> in(size_t(ndof_), 0);
        for (int k : selection_) in[size_t(k)] = 1;
        for (int k = 0; k < ndof_; ++k)
            if (!in[size_t(k)]) unselected_.push_back(k);
    }
    weight_slot_.assign(size_t(ndof_ / 4), -1);
    std::vector<int> column_of(size_t(ndof_), -1);
    for (size_t j = 0; j < red_.free_dofs.size(); ++j) column_of[size_t(red_.free_dofs[j])] = int(j);
    for (int i = 0; i < ndof_ / 4; ++i) {
        const int j = column_of[size_t(4 * i + 3)];
        // A free weight that no dependent coordinate involves.
        if (j >= 0 && red_.G.col(j).nonZeros() == 1) weight_slot_[size_t(i)] = j;
    }
    point_slots_.assign(size_t(ndof_ / 4), std::array<int, 4>{{-1, -1, -1, -1}});
    for (int i = 0; i < ndof_ / 4; ++i) {
        std::array<int, 4> sl{{-1, -1, -1, -1}};
        bool pure = true;
        for (int k = 0; k < 4; ++k) {
            const int j = column_of[size_t(4 * i + k)];
            pure = pure && j >= 0 && red_.G.col(j).nonZeros() == 1;
            sl[size_t(k)] = j;
        }
        if (pure) point_slots_[size_t(i)] = sl;
    }
    gauge_free_.assign(patches_.size(), false);
    // A weight penalty (§5.4) fixes the scale itself.
    for (size_t k = 0; k < patches_.size() && !set_.frozen && set_.weight_penalty == 0.0; ++k) {
        bool all = true;
        for (int i = 0; i < patches_[k].model.ncp(); ++i) all = all && weight_slot_[size_t(patches_[k].offset / 4 + i)] >= 0;
        gauge_free_[k] = all;
    }
}

void Simulation::expand(const Eigen::VectorXd& q, Eigen::VectorXd& p) const {
    if (selection_.empty()) {
        p.noalias() = red_.G * q;
        return;
    }
    // Coordinates outside the selection stay 0: only the first use clears.
    if (p.size() != ndof_) p.setZero(ndof_);
    for (size_t j = 0; j < selection_.size(); ++j) p[selection_[j]] = q[Eigen::Index(j)];
}

void Simulation::restrict_to_q(const Eigen::VectorXd& y, Eigen::VectorXd& q) const {
    if (selection_.empty()) {
        q.noalias() = red_.G.transpose() * y;
        return;
    }
    q.resize(Eigen::Index(selection_.size()));
    for (size_t j = 0; j < selection_.size(); ++j) q[Eigen::Index(j)] = y[selection_[j]];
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

void Simulation::set_velocity(const Eigen::VectorXd& v) {
    require(v.size() == ndof_, "velocity: expected " + std::to_string(ndof_) + " values");
    require(v.allFinite(), "velocity: must be finite");
    // Only velocities the constraints allow: project through G.
    const Eigen::VectorXd q = q_of(p_), dq = q_of(p_ - set_.dt * v);
    p_prev_ = p_of(dq);
    for (int i = 3; i < ndof_; i += 4)
        require(p_prev_[i] > 0, "velocity: the weights would not stay positive one step back");
    (void)q;
    fresh_ = false;
    C_prev_.resize(0);
    physics_->reset_history();
}

Eigen::VectorXd Simulation::velocity() const {
    return fresh_ ? Eigen::VectorXd::Zero(ndof_) : Eigen::VectorXd((p_ - p_prev_) / set_.dt);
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

void Simulation::move_spring(int h, const Eigen::Vector3d* target, const double* params, const double* stiffness) {
    Spring s = spring(h);
    if (target) s.target = *target;
    if (stiffness) s.stiffness = *stiffness;
    if (params)
        for (int d = 0; d < patches_[size_t(s.patch)].model.dim(); ++d) s.params[d] = params[d];
    validate_spring(patches_, s);
    springs_[size_t(h)] = s;
}

void Simulation::remove_spring(int h) {
    spring(h);
    springs_[size_t(h)].alive = false;
}

int Simulation::add_spring_set(const SpringSet& s) {
    validate_spring_set(patches_, s);
    spring_sets_.push_back(s);
    return int(spring_sets_.size()) - 1;
}

const SpringSet& Simulation::spring_set(int h) const {
    require(h >= 0 && h < int(spring_sets_.size()) && spring_sets_[size_t(h)].alive,
            "springs: unknown spring set " + std::to_string(h));
    return spring_sets_[size_t(h)];
}

void Simulation::update_spring_set(int h, const SpringSet& s) {
    spring_set(h);
    validate_spring_set(patches_, s);
    spring_sets_[size_t(h)] = s;
}

void Simulation::remove_spring_set(int h) {
    spring_set(h);
    spring_sets_[size_t(h)].alive = false;
}

void Simulation::set_generalized_force(const Eigen::VectorXd& f) {
    require(f.size() == 0 || f.size() == ndof_,
            "generalized force: expected " + std::to_string(ndof_) + " values");
    require(f.allFinite(), "generalized force: must be finite");
    generalized_force_ = f;
}

int Simulation::element_count(int k) const {
    require(k >= 0 && k < int(patches_.size()), "element: model index out of range");
    return patches_[size_t(k)].elements.size();
}

Eigen::MatrixXd Simulation::element_box(int k, int e) const {
    require(e >= 0 && e < element_count(k), "element: index out of range");
    const Element& el = patches_[size_t(k)].elements.elements()[size_t(e)];
    const int D = patches_[size_t(k)].model.dim();
    Eigen::MatrixXd box(2, D);
    for (int d = 0; d < D; ++d) box(0, d) = el.lo[d], box(1, d) = el.hi[d];
    return box;
}

std::pair<Eigen::MatrixXd, Eigen::VectorXd> Simulation::element_rule(int k, int e) const {
    require(e >= 0 && e < element_count(k), "element: index out of range");
    const Element& el = patches_[size_t(k)].elements.elements()[size_t(e)];
    return {el.qp, el.qw};
}

void Simulation::rebuild_physics() {
    physics_ = std::make_unique<Physics>(patches_, set_.frozen);
    physics_->set_threads(set_.threads);
    physics_->set_lazy_tolerance(set_.matrix_tolerance);
    weight_terms_ready_ = false;
    fresh_ = true;
    p_prev_ = p_;
}

void Simulation::set_element_rule(int k, int e, const Eigen::MatrixXd& points, const Eigen::VectorXd& weights) {
    require(e >= 0 && e < element_count(k), "element: index out of range");
    patches_[size_t(k)].elements.set_rule(patches_[size_t(k)].model, e, points, weights);
    rebuild_physics();
}

void Simulation::set_element_rules(int k, const std::vector<int>& elements, const std::vector<Eigen::MatrixXd>& points,
                                   const std::vector<Eigen::VectorXd>& weights) {
    require(elements.size() == points.size() && points.size() == weights.size(),
            "quadrature: elements, points and weights lists differ in length");
    for (size_t i = 0; i < elements.size(); ++i) {
        require(elements[i] >= 0 && elements[i] < element_count(k), "element: index out of range");
        patches_[size_t(k)].elements.set_rule(patches_[size_t(k)].model, elements[i], points[i], weights[i]);
    }
    rebuild_physics();
}

void Simulation::set_element_density(int k, int e, const Eigen::MatrixXd& samples) {
    require(e >= 0 && e < element_count(k), "element: index out of range");
    patches_[size_t(k)].elements.set_density(e, samples, patches_[size_t(k)].model.dim());
    rebuild_physics();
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

// y = (a M + b D + c K) x including the weights' own inertia and damping.
void Simulation::apply_system(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                              bool extrapolate) const {
    physics_->apply(a, b, c, x, y, extrapolate);
    if (set_.frozen) return;
    const double e = a * weight_mass_ + b * weight_damping_;
    if (e != 0.0)
        for (int i = 3; i < ndof_; i += 4) y[i] += e * x[i];
}

// Weights have little inertia where the control points lie near the
// surface, and none at all along whole families of directions when the
// homogeneous net is degenerate (any planar patch with an affine
// parametrization: δH = λ H for low-degree λ leaves s unchanged). Motion
// there costs no energy and the linear systems are singular. A small
// intrinsic mass and damping of each weight, a fraction of the average
// weight diagonal of M and D (Settings::weight_inertia), makes them well
// posed without changing any equilibrium (the terms vanish at rest).
void Simulation::calibrate_weight_terms() {
    if (set_.frozen || weight_terms_ready_) return;
    Eigen::VectorXd dm(ndof_), dd(ndof_);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(ndof_);
    physics_->combine(1, 0, 0, false);
    dm = physics_->combined_diagonal();
    physics_->combine(0, 1, 0, false);
    dd = physics_->combined_diagonal();
    double sm = 0, sd = 0;
    int n = 0;
    for (int i = 3; i < ndof_; i += 4, ++n) sm += dm[i], sd += dd[i];
    const double rho = set_.weight_inertia;
    weight_mass_ = n ? rho * sm / n : 0.0;
    weight_damping_ = n ? rho * sd / n : 0.0;
    if (!(weight_mass_ > 0) && !(weight_damping_ > 0)) weight_mass_ = weight_damping_ = 1e-12;
    weight_terms_ready_ = true;
}

void Simulation::refresh_physics() {
    Physics::Loads loads;
    loads.force = force_;
    loads.pressure = pressure_;
    loads.cross = !set_.frozen;
    loads.p_prev = fresh_ ? nullptr : &p_prev_;
    physics_->update(p_, loads);
    calibrate_weight_terms();
    terms_ = spring_terms(patches_, springs_, p_, !set_.frozen);
    for (const SpringSet& set : spring_sets_) spring_set_terms(patches_, set, p_, !set_.frozen, terms_);
}

Eigen::VectorXd Simulation::loads() const {
    Eigen::VectorXd f = physics_->load();
    add_spring_loads(terms_, patches_, 1.0, f);
    if (generalized_force_.size() == ndof_) f += generalized_force_;
    return f;
}

void Simulation::project_weights(Eigen::VectorXd& q) const {
    if (set_.frozen) return;
    // Scaling every weight of a patch leaves its shape unchanged (eq. 5): when
    // all of them are free, fix that gauge by keeping their mean, so that
    // the scale cannot drift into the positivity bound.
    for (size_t k = 0; k < patches_.size(); ++k) {
        if (!gauge_free_[k]) continue;
        const Patch& patch = patches_[k];
        double sum = 0, sum0 = 0, low = 1e300;
        for (int i = 0; i < patch.model.ncp(); ++i) {
            const double w = q[weight_slot_[size_t(patch.offset / 4 + i)]];
            sum += w;
            low = std::min(low, w);
            sum0 += w0_[patch.offset / 4 + i];
        }
        // A pure scaling, and only if it keeps every weight off the bound:
        // scaling weights that rest on it would change the shape.
        const double f = sum > 0 ? sum0 / sum : 1.0;
        if (sum > 0 && low * f >= weight_min_ * (1.0 + 1e-12) && low > weight_min_ * (1.0 + 1e-12))
            for (int i = 0; i < patch.model.ncp(); ++i) q[weight_slot_[size_t(patch.offset / 4 + i)]] *= f;
    }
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
    // Weight terms: their own small inertia and damping (see
    // calibrate_weight_terms), the penalty of §5.4, and a proximal term at
    // round-off level for schemes without inertia.
    double eps_w = 0.0;
    if (!set_.frozen) eps_w = a * weight_mass_ + b * weight_damping_ + 1e-12 * (weight_mass_ + weight_damping_);
    const double wpen = set_.frozen ? 0.0 : 2.0 * set_.weight_penalty * c;
    Eigen::VectorXd r = r0;
    if (!set_.frozen)
        for (int i = 3; i < ndof_; i += 4) {
            diag[i] += eps_w + wpen;
            r[i] += 1e-12 * (weight_mass_ + weight_damping_) * p_[i] + wpen * w0_[i / 4];
        }
    auto A_full = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
        physics_->apply_combined(x, y);
        apply_springs(terms_, patches_, c, x, y);
        if (!set_.frozen)
            for (int i = 3; i < ndof_; i += 4) y[i] += (eps_w + wpen) * x[i];
    };
    const SparseMatrix& G = red_.G;
    Eigen::VectorXd tmp_p, tmp_y(ndof_);
    // Coordinates held at their value (weights resting on the positivity
    // bound) are removed from the solve: the iteration stays where they are 0.
    const bool masked = held_.size() == size_t(q.size()) &&
                        std::find(held_.begin(), held_.end(), 1) != held_.end();
    auto mask = [&](Eigen::VectorXd& v) {
        if (masked)
            for (Eigen::Index j = 0; j < v.size(); ++j)
                if (held_[size_t(j)]) v[j] = 0.0;
    };
    auto A_q = [&](const Eigen::VectorXd& xq, Eigen::VectorXd& yq) {
        expand(xq, tmp_p);
        A_full(tmp_p, tmp_y);
        restrict_to_q(tmp_y, yq);
        mask(yq);
    };
    // Solve for the correction δ of the guess q: one product gives the
    // initial residual Gᵀ(r - A (G q + q0)).
    Eigen::VectorXd p_guess, Ap(ndof_), rhs;
    expand(q, p_guess);
    p_guess += red_.q0;
    A_full(p_guess, Ap);
    restrict_to_q(r - Ap, rhs);
    mask(rhs);
    Eigen::VectorXd dq = G_squared_t_ * diag;
    // Block Jacobi: a control point's x, y, z and w are strongly coupled
    // through its weight column of J (the P blocks).
    std::vector<Eigen::Matrix4d> blocks;
    if (!set_.frozen) {
        blocks = physics_->combined_point_blocks();
        add_spring_point_blocks(terms_, patches_, c, blocks);
        for (auto& B : blocks) B(3, 3) += eps_w + wpen;
    }
    std::vector<Eigen::Matrix4d> inv_blocks(blocks.size());
    std::vector<char> use_block(blocks.size(), 0);
    for (size_t i = 0; i < blocks.size(); ++i) {
        if (point_slots_[i][0] < 0) continue;
        Eigen::LLT<Eigen::Matrix4d> llt(blocks[i]);
        if (llt.info() != Eigen::Success) continue;
        inv_blocks[i] = llt.solve(Eigen::Matrix4d::Identity());
        use_block[i] = 1;
    }
    const Eigen::VectorXd inv_d = dq.cwiseAbs().cwiseMax(1e-300).cwiseInverse();
    auto precond = [&](const Eigen::VectorXd& rq, Eigen::VectorXd& z) {
        z = inv_d.cwiseProduct(rq);
        for (size_t i = 0; i < use_block.size(); ++i) {
            if (!use_block[i]) continue;
            const auto& sl = point_slots_[i];
            Eigen::Vector4d v(rq[sl[0]], rq[sl[1]], rq[sl[2]], rq[sl[3]]);
            Eigen::Vector4d w = inv_blocks[i] * v;
            for (int k = 0; k < 4; ++k) z[sl[size_t(k)]] = w[k];
        }
        mask(z);
    };
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(q.size());
    // Below round-off of the full right-hand side there is nothing to solve.
    Eigen::VectorXd Gt_r;
    restrict_to_q(r, Gt_r);
    const double floor = 1e-15 * Gt_r.norm();
    const bool jacobi = !masked && std::find(use_block.begin(), use_block.end(), 1) == use_block.end();
    CGReport rep;
    if (jacobi && !selection_.empty()) {
        // G only selects: iterate over p itself with the fixed coordinates
        // held at 0 (the same iterates, without a gather and a scatter
        // around every product).
        auto A_p = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
            A_full(x, y);
            for (int k : unselected_) y[k] = 0.0;
        };
        Eigen::VectorXd rhs_p = Eigen::VectorXd::Zero(ndof_), inv_p = Eigen::VectorXd::Zero(ndof_);
        for (size_t j = 0; j < selection_.size(); ++j) {
            rhs_p[selection_[j]] = rhs[Eigen::Index(j)];
            inv_p[selection_[j]] = inv_d[Eigen::Index(j)];
        }
        Eigen::VectorXd delta_p = Eigen::VectorXd::Zero(ndof_);
        rep = jacobi_cg(A_p, rhs_p, inv_p, delta_p, max_iter, tol, floor);
        restrict_to_q(delta_p, delta);
    } else {
        rep = jacobi ? jacobi_cg(A_q, rhs, inv_d, delta, max_iter, tol, floor)
                     : preconditioned_cg(A_q, rhs, precond, delta, max_iter, tol, floor);
    }
    iterations = rep.iterations;
    q += delta;
    residual = rep.residual;
    if (rep.indefinite) return false;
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
    auto cross = [&]() {  // dynamic weights: ∫μ Jᵀ s⁻ (frozen: M p⁻, folded into the products)
        Eigen::VectorXd cr = physics_->cross(ex && set_.scheme == Scheme::Implicit);
        for (int i = 3; i < ndof_; i += 4) cr[i] += weight_mass_ * pm[i];
        return cr;
    };
    Eigen::VectorXd qm = q_of(pm), q = q_of(p_);
    Eigen::VectorXd guess;
    switch (set_.scheme) {
        case Scheme::Implicit: {  // eq. (29)
            a = 4, b = 2 * h, c = 4 * h * h;
            // Mass terms 4 ∫μ Jᵀ (s⁺ - 2 s + s⁻) with s⁺ ≈ J p⁺ + (s⁻ - J p⁻): the
            // bracket is the second-order remainder of the linearization, so
            // the velocity-quadratic force J̇ ṗ of eq. (17) is kept whole. With
            // frozen weights (cross = M p⁻) this is eq. (29) exactly; the
            // paper's own form keeps only part of J̇ ṗ and drifts in energy.
            apply_system(8, 0, 0, p_, r, ex);
            if (set_.frozen) {  // cross = M p⁻: one product with (-3 - 1) M
                apply_system(-4.0, 2 * h, 0, pm, y, ex);
                r += y + c * F;
            } else {
                apply_system(4.0, 2 * h, 0, pm, y, ex);
                r += y - 8.0 * cross() + c * F;
            }
            guess = 2 * q - qm;
            break;
        }
        case Scheme::Explicit: {  // eq. (47)
            a = 1;
            // As for eq. (29): s⁺ ≈ J p⁺ + (s⁻ - J p⁻) keeps J̇ ṗ whole.
            apply_system(2, -h, -h * h, p_, r, false);
            if (set_.frozen) {  // cross = M p⁻: one product with -M
                apply_system(-1.0, h, 0, pm, y, false);
                r += y + h * h * F;
            } else {
                apply_system(1.0, h, 0, pm, y, false);
                r += y - 2.0 * cross() + h * h * F;
            }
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
            apply_system(0, 1, 0, p_, r, false);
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
    Eigen::VectorXd start = guess;
    const bool extrap = ex && set_.scheme == Scheme::Implicit && physics_->has_history();
    const Eigen::VectorXd r_extrap = r;
    // Positivity of the weights (§5.4) as an active set: a weight that the
    // step would push below the bound rests on it and the step is solved
    // again with it held, so that the other coordinates stay consistent.
    held_.assign(size_t(start.size()), 0);
    for (int round = 0; round < 4; ++round) {
        guess = start;
        int its1 = 0;
        bool ok = solve_reduced(a, b, c, r_extrap, guess, set_.cg_max_iterations, set_.cg_tolerance, its1, res,
                                C_now.size() > 0, C_now.size() ? &C_target : nullptr, extrap);
        its += its1;
        if (!ok && extrap) {
            // The extrapolated matrix (eq. 30) lost definiteness in a fast
            // change: take this step with the current matrices.
            guess = start;
            apply_system(8, 0, 0, p_, r, false);
            apply_system(4, 2 * h, 0, pm, y, false);
            Eigen::VectorXd cr = physics_->cross(false);
            for (int i = 3; i < ndof_; i += 4) cr[i] += weight_mass_ * pm[i];
            r += y - 8.0 * cr + c * F;
            solve_reduced(a, b, c, r, guess, set_.cg_max_iterations, set_.cg_tolerance, its1, res, C_now.size() > 0,
                          C_now.size() ? &C_target : nullptr, false);
            its += its1;
        }
        if (set_.frozen) break;
        bool violated = false;
        for (size_t i = 0; i < weight_slot_.size(); ++i) {
            const int j = weight_slot_[i];
            if (j < 0 || held_[size_t(j)] || guess[j] >= weight_min_) continue;
            held_[size_t(j)] = 1;
            start[j] = weight_min_;
            violated = true;
        }
        if (!violated) break;
    }
    held_.clear();
    project_weights(guess);
    Eigen::VectorXd p_new = p_of(guess);
    if (!p_new.allFinite() || (p_new - p_).cwiseAbs().maxCoeff() > 1e3 * scale_)
        throw NumericalError("simulation diverged (a step moved the model by more than a thousand times its size): "
                             "use a smaller dt, more damping, or frozen weights");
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

// Largest relative change of a weight between two states.
static double weight_change(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    double m = 0;
    for (Eigen::Index i = 3; i < a.size(); i += 4) m = std::max(m, std::abs(a[i] - b[i]) / std::min(a[i], b[i]));
    return m;
}

// One step of length h. With dynamic weights a step is linearized in them:
// when it would change a weight by more than half, it is taken as two steps
// of h/2 instead (recursively), which keeps stiff weight motion stable.
void Simulation::advance(double h, int depth, StepReport& rep) {
    const double dt = set_.dt;
    if (set_.frozen || depth >= 10) {
        set_.dt = h;
        step_once(rep);
        set_.dt = dt;
        return;
    }
    const Eigen::VectorXd p0 = p_, pm0 = p_prev_, C0 = C_prev_;
    const bool fresh0 = fresh_;
    set_.dt = h;
    bool ok = true;
    try {
        step_once(rep);
        ok = p_.allFinite() && weight_change(p_, p0) <= 0.5;
    } catch (const NumericalError&) {
        ok = false;
    }
    set_.dt = dt;
    if (ok) return;
    // Back to the start, with the velocity kept for the shorter step.
    p_ = p0;
    C_prev_ = C0;
    fresh_ = fresh0;
    p_prev_ = fresh0 ? p0 : Eigen::VectorXd(p0 - 0.5 * (p0 - pm0));
    physics_->reset_history();
    ++rep.substeps;
    advance(0.5 * h, depth + 1, rep);
    const Eigen::VectorXd mid = p_;
    advance(0.5 * h, depth + 1, rep);
    p_prev_ = p_ - 2.0 * (p_ - mid);  // velocity over the full step h
    physics_->reset_history();
}

StepReport Simulation::step(int n) {
    require(n >= 0, "step: the number of steps must be >= 0");
    StepReport rep;
    for (int i = 0; i < n; ++i) {
        advance(set_.dt, 0, rep);
        ++rep.steps;
    }
    return rep;
}

EnergyReport Simulation::energy() const {
    EnergyReport e;
    Eigen::VectorXd v = fresh_ ? Eigen::VectorXd::Zero(ndof_) : Eigen::VectorXd((p_ - p_prev_) / set_.dt);
    FieldEnergy f = field_energy(patches_, p_, v, Eigen::Vector3d::Zero(), set_.threads);
    e.kinetic = f.kinetic;
    if (!set_.frozen)  // the weights' own inertia is part of the simulated system
        for (int i = 3; i < ndof_; i += 4) e.weight_kinetic += 0.5 * weight_mass_ * v[i] * v[i];
    e.potential = f.deformation;
    std::vector<SpringTerm> terms = spring_terms(patches_, springs_, p_, !set_.frozen);
    for (const SpringSet& set : spring_sets_) spring_set_terms(patches_, set, p_, !set_.frozen, terms);
    e.springs = spring_energy(terms);
    if (generalized_force_.size() == ndof_) e.springs -= generalized_force_.dot(p_);  // potential of a constant force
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
        // The size of the individual elastic forces (diag(A) |p|) keeps the
        // measure meaningful at an unloaded equilibrium, where f and A p vanish.
        const Eigen::VectorXd own = A.diagonal().cwiseAbs().cwiseProduct(p_.cwiseAbs());
        ref = std::max({ref, (red_.G.transpose() * F).norm(), (red_.G.transpose() * Ap).norm(),
                        1e-8 * (red_.G.transpose() * own).norm(), 1e-300});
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
    RelaxReport rep = relax_dynamic_steps(tol, max_steps);
    if (!nonlinear_.empty()) {  // back to the reduction of the linear constraints
        red_ = base_red_;
        index_reduction();
    }
    if (!rep.converged && nonlinear_.empty()) {
        // The weights stalled in a flat valley: finish with the positions'
        // exact equilibrium for the weights reached (one direct solve), and
        // say the weights stalled rather than converged.
        std::vector<Patch> copy = patches_;
        for (Patch& patch : copy) patch.model.set_p(p_.segment(patch.offset, patch.model.ndof()));
        Settings fs = set_;
        fs.frozen = true;
        Simulation frozen(copy, constraints_, fs);
        for (const Spring& sp : springs_)
            if (sp.alive) frozen.add_spring(sp);
        for (const SpringSet& set : spring_sets_)
            if (set.alive) frozen.add_spring_set(set);
        frozen.set_force(force_);
        frozen.set_pressure(pressure_);
        if (generalized_force_.size()) frozen.set_generalized_force(generalized_force_);
        RelaxReport fr = frozen.relax(tol, 50);
        if (fr.converged) {
            p_ = frozen.p();
            rep.positions_residual = fr.residual;
            rep.converged = rep.weights_stalled;
        }
    }
    return rep;
}

RelaxReport Simulation::relax_dynamic_steps(double tol, int max_steps) {
    RelaxReport rep;
    base_red_ = red_;
    double tau = 10.0 * set_.dt;
    double ref = 0;
    const double conservative = pressure_ == 0.0;
    // Merit: Π plus a penalty on the nonlinear constraints, so that a step
    // must improve the energy or the constraint error (the multipliers only
    // meet the linearized constraints).
    const double rho = 1e4 * (std::abs(total_potential()) + 1.0) / (scale_ * scale_);
    auto merit = [&]() {
        double m = total_potential();
        if (!nonlinear_.empty()) m += rho * constraint_values().squaredNorm();
        return m;
    };
    double Pi = merit();
    std::vector<double> history;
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
        // KKT at the positivity bound: a weight resting on it may be pushed down.
        for (size_t i = 0; i < weight_slot_.size(); ++i) {
            const int j = weight_slot_[i];
            if (j >= 0 && p_[4 * Eigen::Index(i) + 3] <= weight_min_ * (1.0 + 1e-9) && g[j] < 0) g[j] = 0.0;
        }
        Eigen::VectorXd own(ndof_);
        physics_->combine(0, 0, 1, false);
        own = physics_->combined_diagonal().cwiseAbs().cwiseProduct(p_.cwiseAbs());
        ref = std::max({ref, (red_.G.transpose() * F).norm(), (red_.G.transpose() * Kp).norm(),
                        1e-8 * (red_.G.transpose() * own).norm(), 1e-300});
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
        // A first-order step (eq. 34) of length τ gives a descent direction
        // (its matrix D/τ + K is positive definite); weights with little
        // inertia can make it long, so a backtracking line search keeps Π
        // decreasing.
        Eigen::VectorXd p_save = p_;
        // Nonlinear constraints: linearized at this state into linear rows
        // (Cp p⁺ + C - Cp p = 0) and reduced with the others for this step.
        const bool relinearize = !nonlinear_.empty();
        if (relinearize) {
            std::vector<LinearRow> rows = base_rows_;
            for (const GeometricConstraint& gc : nonlinear_) {
                Eigen::VectorXd c1;
                std::vector<LinearRow> Cp;
                Constraints::evaluate(patches_, p_, gc, c1, Cp);
                for (int i = 0; i < c1.size(); ++i) {
                    double cpp = 0;
                    for (const auto& e : Cp[size_t(i)].entries) cpp += e.second * p_[e.first];
                    Cp[size_t(i)].b = c1[i] - cpp;
                    rows.push_back(std::move(Cp[size_t(i)]));
                }
            }
            red_ = constraints_.reduce(ndof_, rows, true);
            index_reduction();
        }
        const Eigen::VectorXd C_target = Eigen::VectorXd::Zero(C.size());
        Eigen::VectorXd r(ndof_);
        apply_system(0, 1.0 / tau, 0, p_save, r, false);
        r += F;
        Eigen::VectorXd q0v = q_of(p_save), q = q0v;
        int its = 0;
        double res = 0;
        // Weights resting on the positivity bound that the step would push
        // further down are held (active set), so that the direction stays
        // one of descent for the bounded problem.
        held_.assign(size_t(q0v.size()), 0);
        for (int round = 0; round < 4; ++round) {
            q = q0v;
            solve_reduced(0, 1.0 / tau, 1.0, r, q, 4000, 1e-12, its, res, false, nullptr, false);
            bool more = false;
            for (size_t i = 0; i < weight_slot_.size(); ++i) {
                const int j = weight_slot_[i];
                if (j < 0 || held_[size_t(j)]) continue;
                if (q0v[j] <= weight_min_ * (1.0 + 1e-9) && q[j] < q0v[j]) held_[size_t(j)] = 1, more = true;
            }
            if (!more) break;
        }
        held_.clear();
        const Eigen::VectorXd dq = q - q0v;
        bool accepted = false;
        double alpha = 1.0, taken = 0.0;
        for (int attempt = 0; attempt < 30 && !accepted; ++attempt, alpha *= 0.5) {
            Eigen::VectorXd qa = q0v + alpha * dq;
            project_weights(qa);
            p_ = p_of(qa);
            if (!p_.allFinite()) continue;
            const double Pi_new = merit();
            if (std::getenv("DNURBS_DEBUG"))
                fprintf(stderr, "relax it %d alpha %g tau %g Pi %.15g -> %.15g cg %d\n", it, alpha, tau, Pi, Pi_new, its);
            // Near the minimum Π changes below round-off: do not let that stall.
            if (!conservative || Pi_new <= Pi + 1e-13 * (std::abs(Pi) + 1.0)) {
                accepted = true;
                taken = alpha;
                Pi = Pi_new;
            }
        }
        if (!accepted) {
            p_ = p_save;
            break;
        }
        // Weights can slide for ever along a valley where Π barely changes:
        // stop when fifty iterations together gained nothing measurable.
        history.push_back(Pi);
        if (history.size() > 50 && history[history.size() - 51] - Pi <= 1e-13 * (std::abs(Pi) + 1.0)) {
            rep.weights_stalled = true;
            break;
        }
        tau = taken >= 0.99 ? std::min(tau * 4.0, 1e12 * set_.dt) : std::max(tau * 0.5, 1e-6 * set_.dt);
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
