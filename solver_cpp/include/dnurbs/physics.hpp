// SPDX-License-Identifier: GPL-3.0-or-later
// The global mass, damping and stiffness operators of one or more D-NURBS
// patches, applied element by element without assembling global matrices
// (§6). Generalized coordinates of all patches are concatenated: patch k owns
// p[offset_k, offset_k + 4 ncp_k).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <vector>

#include "dnurbs/assembled_operator.hpp"
#include "dnurbs/element_matrices.hpp"

namespace dnurbs {

struct Patch {
    Patch(Model m, Material mat, std::array<int, 3> nq);
    Model model;
    Material material;
    ElementSet elements;
    int offset = 0;
};

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class KroneckerOperator;

// Matrices of all patches at one state. With frozen weights only the position
// blocks exist and are recomputed only when the weights change (§6.4).
class Physics {
public:
    Physics(std::vector<Patch>& patches, bool frozen);
    ~Physics();

    bool frozen() const { return frozen_; }
    int ndof() const { return ndof_; }
    void set_threads(int n);
    // Dynamic weights: keep an element's matrices while its control points
    // move less than tol x its size (and its weights less than tol,
    // relative). 0 re-forms every element every step (the paper).
    void set_lazy_tolerance(double tol) { lazy_tol_ = tol; }
    int threads() const { return threads_; }

    // Re-form element matrices at global coordinates p; the previous state's
    // are kept for the extrapolation of eq. (30). `loads` also integrates the
    // constant force density and pressure, `cross` the ∫ μ Jᵀ s(t-Δt) term.
    struct Loads {
        Eigen::Vector3d force = Eigen::Vector3d::Zero();
        double pressure = 0.0;
        bool cross = false;
        // p(t - Δt) for the cross term when no history is kept (may be null:
        // then s(t - Δt) = s(t)).
        const Eigen::VectorXd* p_prev = nullptr;
    };
    void update(const Eigen::VectorXd& p, const Loads& loads);
    // Forget the previous state (no extrapolation on the next step).
    void reset_history() {
        have_prev_ = false;
        history_valid_ = false;
    }
    bool has_history() const { return have_prev_; }

    // y = (a M + b D + c K) x with the current matrices, or with those
    // extrapolated to t + Δt (eq. 30: 2 X(t) - X(t - Δt)).
    void apply(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y,
               bool extrapolate) const;
    // Cache A = a M + b D + c K for repeated products (conjugate gradients).
    void combine(double a, double b, double c, bool extrapolate);
    void apply_combined(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
    Eigen::VectorXd combined_diagonal() const;
    // 4x4 diagonal block [x y z w] of A per control point (block Jacobi).
    std::vector<Eigen::Matrix4d> combined_point_blocks() const;

    // ∫ Jᵀ f + pressure load, and ∫ μ J(t)ᵀ s(t - Δt) (global vectors).
    const Eigen::VectorXd& load() const { return load_; }
    // Dynamic weights only; extrapolated: 2 ∫μJ(t)ᵀs(t-Δt) - M(t-Δt) p(t-Δt).
    Eigen::VectorXd cross(bool extrapolate) const;

    // Assembled global matrices on request (N x N, N = ndof).
    SparseMatrix assemble(double a, double b, double c, bool extrapolate) const;

    // Element count over all patches (for reports).
    int element_count() const;

private:
    struct ElementState {
        ElementResult now, prev;
        Eigen::MatrixXd formed;  // (nloc, 4) coordinates the matrices were formed at (lazy mode)
        Eigen::MatrixXd load;    // (nloc, 4) load integrated then
        double size = 0;         // extent of the element's control points then
    };
    template <class F> void for_elements(F&& f) const;
    int terms_of(const ElementState& st, double a, double b, double c, bool extrapolate, const Blocks** terms,
                 double* coeffs) const;
    bool weights_changed(const Eigen::VectorXd& p) const;

    std::vector<Patch>& patches_;
    bool frozen_;
    int ndof_ = 0;
    int threads_ = 1;
    double lazy_tol_ = 0.0;
    bool have_prev_ = false;
    bool have_now_ = false;
    bool history_valid_ = false;
    std::vector<std::vector<ElementState>> state_;   // [patch][element]
    // Per patch: M, D, K assembled now and one step before (eq. 30), and
    // the combination of the last combine(). D is left unassembled when
    // every element's damping is damping_scale x its mass.
    struct Assembled {
        std::shared_ptr<const PairPattern> pattern;
        AssembledOperator M, D, K;
        AssembledOperator M_prev, D_prev, K_prev;
        AssembledOperator combined;
        double d_scale = 0.0, d_scale_prev = 0.0;   // D = d_scale M when d_scaled
        bool d_scaled = true, d_scaled_prev = true;
    };
    // Dynamic weights without lazy matrices: element matrices go straight
    // into the assembled ones while hot in cache and are not kept.
    bool fused() const { return !frozen_ && lazy_tol_ == 0.0; }
    template <class F> void for_elements_by_colour(F&& f) const;
    void begin_assembly(size_t k, bool keep_previous);
    void assemble_patch(size_t k);
    int global_terms(const Assembled& g, double a, double b, double c, bool extrapolate,
                     const AssembledOperator** ops, double* coeffs) const;
    std::vector<Assembled> assembled_;                // [patch]
    std::vector<ElementResult> scratch_results_;      // [thread] fused element matrices
    std::vector<std::vector<Eigen::MatrixXd>> s_prev_; // [patch][element] (nqp, 3)
    Eigen::VectorXd frozen_weights_;
    Eigen::VectorXd load_, cross_, mp_now_, mp_prev_;
    Loads loads_cached_;
    bool loads_valid_ = false;
    std::unique_ptr<KroneckerOperator> kron_;  // frozen separable fast path
    std::array<double, 3> kron_abc_{{0, 0, 0}};
};

}  // namespace dnurbs
