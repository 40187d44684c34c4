// SPDX-License-Identifier: GPL-3.0-or-later
// Element mass, damping and stiffness matrices (eqs. 12, 14, 16) by the
// element's quadrature (§6.2), in the structured form the Jacobian allows:
// the 4n x 4n matrix Σ c JᵀJ has 3x3 blocks S_ij·I₃ between positions, a
// 3-vector between a position and a weight, and a scalar between weights.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/element.hpp"
#include "dnurbs/material.hpp"

namespace dnurbs {

// A symmetric 4n x 4n element matrix in structured form.
//  (4i+x, 4j+x) = S(i,j);  (4i+x, 4j+3) = P[x](i,j);  (4i+3, 4j+3) = Q(i,j).
// With frozen weights only S exists (P, Q empty).
struct Blocks {
    Eigen::MatrixXd S, P[3], Q;
    bool has_weights() const { return Q.size() > 0; }
    void set_zero(int nloc, bool weights);
    // y_loc += scale * this * x_loc; x_loc, y_loc are (nloc, 4) [x y z w] rows.
    void apply(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::MatrixXd> y, double scale = 1.0) const;
    // this = Σ coeffs[t] * terms[t], reusing this object's storage.
    void assign_combination(const Blocks* const* terms, const double* coeffs, int count, int nloc, bool weights);
};

struct ElementRequest {
    bool weights = true;      // dynamic weights: weight columns of J too
    bool mass = true, damping = true, stiffness = true;
    const Eigen::MatrixXd* s_prev = nullptr;  // (nqp, 3) s at t-Δt: cross term of eq. (29)
    const Eigen::Vector3d* force = nullptr;   // constant force density f (eq. 18)
    double pressure = 0.0;                    // force P (s_u x s_v) (surfaces only)
};

struct ElementResult {
    Blocks M, D, K;
    bool damping_scales_mass = false;  // D = damping_scale * M (not stored)
    double damping_scale = 0.0;
    Eigen::MatrixXd cross;     // (nloc, 4) ∫ μ Jᵀ s_prev
    Eigen::MatrixXd force;     // (nloc, 4) ∫ Jᵀ f
    Eigen::MatrixXd s_now;     // (nqp, 3) s at the quadrature points
};

void element_matrices(const Model& model, const Element& el, const Eigen::VectorXd& p,
                      const Material& material, const ElementRequest& req, ElementResult& out);

}  // namespace dnurbs
