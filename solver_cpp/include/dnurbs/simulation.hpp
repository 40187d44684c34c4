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
    double residual = 0.0;   // relative CG residual of the last step
    double drift = 0.0;      // max |C(p)| of nonlinear constraints after the last step
    std::vector<double> drift_history;  // per step
};

struct RelaxReport {
    int steps = 0;
    bool converged = false;
    double residual = 0.0;   // relative equilibrium residual |Gᵀ(f - K p)| / reference
    double drift = 0.0;
};

struct EnergyReport {
    double kinetic = 0, potential = 0, springs = 0, weight_penalty = 0;
};

struct Settings {
    double dt = 0.01;
    Scheme scheme = Scheme::Implicit;
    bool frozen = false;
    bool extrapolate = true;      // eq. (30); false: constant extrapolation
    int cg_max_iterations = 10;   // §6.3
    double cg_tolerance = 1e-3;
    double weight_min = 0.0;      // projection bound (§5.4); 0 = 1e-2 * smallest initial weight
    double weight_penalty = 0.0;  // c of c (p_w - p_w⁰)ᵀ(p_w - p_w⁰)
    double baumgarte_a = 0.0;     // 0 = 1 / (4 Δt) (critical damping with b = a)
    double baumgarte_b = -1.0;    // < 0: b = a
    bool least_squares = false;   // inconsistent linear constraints met in least squares
    int threads = 1;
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
    Model model(int patch) const;
    int patch_count() const { return int(patches_.size()); }
    const std::vector<Patch>& patches() const { return patches_; }
    const Reduction& reduction() const { return red_; }
    int nonlinear_count() const { return int(nonlinear_.size()); }
    Eigen::VectorXd constraint_values() const;  // C(p) of the nonlinear constraints

    int add_spring(const Spring& s);
    void move_spring(int handle, const Eigen::Vector3d* target, const double* params);
    void remove_spring(int handle);
    const Spring& spring(int handle) const;
    void set_force(const Eigen::Vector3d& f);
    void set_pressure(double P);

    StepReport step(int n);
    RelaxReport relax(double tol, int max_steps);
    EnergyReport energy() const;

    // Assembled matrices at the current state (N x N), for inspection.
    SparseMatrix matrix(char which);

private:
    struct System;  // one linear solve: operator, diagonal, right-hand side
    void reduce_constraints();
    void refresh_physics();
    Eigen::VectorXd q_of(const Eigen::VectorXd& p) const;
    Eigen::VectorXd p_of(const Eigen::VectorXd& q) const;
    Eigen::VectorXd loads() const;  // constant force + pressure + spring targets at the current terms
    double step_once(StepReport& rep);
    void project_weights(Eigen::VectorXd& q) const;
    double baumgarte_a() const;
    bool solve_reduced(double a, double b, double c, const Eigen::VectorXd& r, Eigen::VectorXd& q,
                       int max_iter, double tol, int& iterations, double& residual, bool with_nonlinear,
                       const Eigen::VectorXd* C_target, bool extrapolate);
    RelaxReport relax_frozen(double tol, int max_steps);
    RelaxReport relax_dynamic(double tol, int max_steps);
    double total_potential();

    std::vector<Patch> patches_;
    Constraints constraints_;
    Settings set_;
    std::unique_ptr<Physics> physics_;
    Reduction red_;
    std::vector<GeometricConstraint> nonlinear_;
    std::vector<Spring> springs_;
    std::vector<SpringTerm> terms_;
    Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
    double pressure_ = 0.0;
    Eigen::VectorXd p_, p_prev_, w0_;
    Eigen::VectorXd C_prev_;
    double weight_min_ = 0.0;
    int ndof_ = 0;
    bool fresh_ = true;  // no history: p(t - Δt) = p(t)
};

}  // namespace dnurbs
