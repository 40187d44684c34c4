// SPDX-License-Identifier: GPL-3.0-or-later
// Time integration of constrained D-NURBS (§6.3–6.4): the implicit scheme of
// eqs. (29)/(31) with the extrapolation of eq. (30), the explicit scheme of
// eqs. (47)/(48), the first-order scheme of eqs. (34)/(35), and relaxation to
// static equilibrium. Every scheme solves a system A p⁺ = r in the reduced
// coordinates of p = G q + q0, Gᵀ A G q⁺ = Gᵀ (r - A q0), matrix-free through
// G; nonlinear constraints are added by Lagrange multipliers with Baumgarte
// stabilization (eqs. 25–27).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dnurbs/constraints.hpp"
#include "dnurbs/physics.hpp"
#include "dnurbs/springs.hpp"

namespace dnurbs {

enum class Scheme { Implicit, Explicit, FirstOrder };
Scheme parse_scheme(const std::string& name);

struct StepReport {
    int steps = 0;
    int cg_iterations = 0;   // total over the steps
    int max_cg_iterations = 0;
    int substeps = 0;        // steps split in two because weights changed too fast
    double residual = 0.0;   // relative CG residual of the last step
    double drift = 0.0;      // max |C(p)| of nonlinear constraints after the last step
    std::vector<double> drift_history;  // per step
};

struct RelaxReport {
    int steps = 0;
    bool converged = false;
    double residual = 0.0;   // relative equilibrium residual |Gᵀ(f - K p)| / reference
    double drift = 0.0;
    // Dynamic weights: the weights stopped lowering the energy measurably
    // (a flat valley) and the positions were solved exactly for them.
    bool weights_stalled = false;
    double positions_residual = 0.0;
};

struct EnergyReport {
    double kinetic = 0, potential = 0, springs = 0, weight_penalty = 0;
    double weight_kinetic = 0;  // ½ m_w |ẇ|² of the weights' own inertia
};

struct Settings {
    double dt = 0.01;
    Scheme scheme = Scheme::Implicit;
    bool frozen = false;
    bool extrapolate = true;      // eq. (30); false: constant extrapolation
    int cg_max_iterations = 10;   // §6.3
    double cg_tolerance = 1e-3;
    double weight_min = 0.0;      // projection bound (§5.4); 0 = 0.1 * smallest initial weight
    double weight_penalty = 0.0;  // c of c (p_w - p_w⁰)ᵀ(p_w - p_w⁰)
    double weight_inertia = 10.0; // own mass and damping of each weight, relative to its average in M, D
    double baumgarte_a = 0.0;     // 0 = 1 / (4 Δt) (critical damping with b = a)
    double baumgarte_b = -1.0;    // < 0: b = a
    bool least_squares = false;   // inconsistent linear constraints met in least squares
    int threads = 1;
    double matrix_tolerance = 0.0;  // dynamic weights: keep element matrices while motion is below this
};

class Simulation {
public:
    Simulation(std::vector<Patch> patches, const Constraints& constraints, const Settings& settings);

    const Settings& settings() const { return set_; }
    void set_dt(double dt);
    void set_cg(int max_iterations, double tolerance);
    void set_extrapolate(bool on) { set_.extrapolate = on; }
    void set_threads(int n);
    void set_baumgarte(double a, double b);
    void set_material(int patch, const Material& m);

    const Eigen::VectorXd& p() const { return p_; }
    // Replace the state (projected onto the linear constraints), at rest.
    void set_p(const Eigen::VectorXd& p);
    // Velocity ṗ (backward difference over the last step); setting it keeps p.
    void set_velocity(const Eigen::VectorXd& v);
    Eigen::VectorXd velocity() const;
    Model model(int patch) const;
    int patch_count() const { return int(patches_.size()); }
    const std::vector<Patch>& patches() const { return patches_; }
    const Reduction& reduction() const { return red_; }
    int nonlinear_count() const { return int(nonlinear_.size()); }
    Eigen::VectorXd constraint_values() const;  // C(p) of the nonlinear constraints

    int add_spring(const Spring& s);
    void move_spring(int h, const Eigen::Vector3d* target, const double* params, const double* stiffness = nullptr);
    void remove_spring(int handle);
    const Spring& spring(int handle) const;
    int add_spring_set(const SpringSet& s);
    void update_spring_set(int handle, const SpringSet& s);
    void remove_spring_set(int handle);
    const SpringSet& spring_set(int handle) const;
    void set_force(const Eigen::Vector3d& f);
    // A constant generalized force f_p added as it is (ndof), e.g. forces
    // mapped from a derived surface to its generators by the chain rule.
    void set_generalized_force(const Eigen::VectorXd& f);
    // Element quadrature (trimming, sampled densities): boxes, rules.
    int element_count(int patch) const;
    Eigen::MatrixXd element_box(int patch, int e) const;  // (2, dim): lo, hi
    std::pair<Eigen::MatrixXd, Eigen::VectorXd> element_rule(int patch, int e) const;
    void set_element_rule(int patch, int e, const Eigen::MatrixXd& points, const Eigen::VectorXd& weights);
    void set_element_density(int patch, int e, const Eigen::MatrixXd& samples);
    // Many rules at once (the physics is rebuilt once).
    void set_element_rules(int patch, const std::vector<int>& elements, const std::vector<Eigen::MatrixXd>& points,
                           const std::vector<Eigen::VectorXd>& weights);
    void set_pressure(double P);

    StepReport step(int n);
    RelaxReport relax(double tol, int max_steps);
    EnergyReport energy() const;

    // Assembled matrices at the current state (N x N), for inspection.
    SparseMatrix matrix(char which);

private:
    struct System;  // one linear solve: operator, diagonal, right-hand side
    void reduce_constraints();
    void index_reduction();
    void refresh_physics();
    void calibrate_weight_terms();
    void apply_system(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                      bool extrapolate) const;
    Eigen::VectorXd q_of(const Eigen::VectorXd& p) const;
    Eigen::VectorXd p_of(const Eigen::VectorXd& q) const;
    Eigen::VectorXd loads() const;  // constant force + pressure + spring targets at the current terms
    double step_once(StepReport& rep);
    void advance(double h, int depth, StepReport& rep);
    void project_weights(Eigen::VectorXd& q) const;
    double baumgarte_a() const;
    bool solve_reduced(double a, double b, double c, const Eigen::VectorXd& r, Eigen::VectorXd& q,
                       int max_iter, double tol, int& iterations, double& residual, bool with_nonlinear,
                       const Eigen::VectorXd* C_target, bool extrapolate);
    RelaxReport relax_frozen(double tol, int max_steps);
    RelaxReport relax_dynamic(double tol, int max_steps);
    RelaxReport relax_dynamic_steps(double tol, int max_steps);
    Reduction base_red_;
    double total_potential();

    std::vector<Patch> patches_;
    Constraints constraints_;
    Settings set_;
    std::unique_ptr<Physics> physics_;
    Reduction red_;
    std::vector<LinearRow> base_rows_;  // the linear rows red_ was reduced from
    std::vector<GeometricConstraint> nonlinear_;
    std::vector<Spring> springs_;
    std::vector<SpringSet> spring_sets_;
    Eigen::VectorXd generalized_force_;
    void rebuild_physics();
    std::vector<SpringTerm> terms_;
    Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
    double pressure_ = 0.0;
    Eigen::VectorXd p_, p_prev_, w0_;
    Eigen::VectorXd C_prev_;
    double weight_min_ = 0.0;
    double weight_mass_ = 0.0, weight_damping_ = 0.0;  // intrinsic terms per weight
    double scale_ = 1.0;  // size of the model, for divergence checks
    bool weight_terms_ready_ = false;
    std::vector<int> weight_slot_;   // (ncp total) column of q holding each weight, or -1
    std::vector<std::array<int, 4>> point_slots_;  // (ncp total) q columns of x, y, z, w, or -1
    std::vector<bool> gauge_free_;  // per patch: all weights free, the scale gauge is ours to fix
    std::vector<char> held_;        // (nq) q coordinates held during one solve
    SparseMatrix G_squared_t_;  // (nq, ndof) Gᵀ with squared entries (index_reduction)
    // (nq) the coordinate each column of G selects when G is a 0/1 selection
    // (only coordinates fixed, none tied to others), else empty: G q and Gᵀ y
    // are then a scatter and a gather instead of sparse products.
    std::vector<int> selection_;
    std::vector<int> unselected_;  // the other coordinates (fixed), when selection_ is set
    void expand(const Eigen::VectorXd& q, Eigen::VectorXd& p) const;    // p = G q (p: ndof)
    void restrict_to_q(const Eigen::VectorXd& y, Eigen::VectorXd& q) const;  // q = Gᵀ y
    int ndof_ = 0;
    bool fresh_ = true;  // no history: p(t - Δt) = p(t)
};

}  // namespace dnurbs
