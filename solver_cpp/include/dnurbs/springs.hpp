// SPDX-License-Identifier: GPL-3.0-or-later
// Hookean springs from material points to targets in space (eq. 19), with a
// delta kernel or a Gaussian one spread over the parameter domain. A spring's
// generalized force f_p = k Jᵀ (d - s) is split as load - B p with
// B = k J_posᵀ J_pos (positions only), so that integrators treat its
// stiffness in the positions implicitly and its pull on the weights
// explicitly.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dnurbs/physics.hpp"

namespace dnurbs {

struct Spring {
    int patch = 0;
    double params[3] = {0, 0, 0};
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    double stiffness = 0.0;
    double spread = 0.0;  // Gaussian kernel width in parameter units; 0 = delta
    bool alive = true;
};

// Many delta springs at once (scattered-data fitting, §7.4): k springs from
// material points params (k, dim) of one patch to targets (k, 3), summed per
// knot-span cell into one term each.
struct SpringSet {
    int patch = 0;
    Eigen::MatrixXd params;    // (k, dim)
    Eigen::MatrixXd targets;   // (k, 3)
    Eigen::VectorXd stiffness; // (k)
    bool alive = true;
};

// One spring's contribution over a set of control points of one patch.
struct SpringTerm {
    int patch = 0;
    std::vector<int> cp;     // (nloc)
    Blocks B;                // k J_posᵀ J_pos (integrated for Gaussian kernels)
    Eigen::MatrixXd load;    // (nloc, 4) k Jᵀ (d - s) + B p, at the state the term was built
    double energy = 0;       // ½ k |d - s|² (integrated) at that state
};

void validate_spring(const std::vector<Patch>& patches, const Spring& s);
void validate_spring_set(const std::vector<Patch>& patches, const SpringSet& s);
// Terms of a spring set, one per touched cell, appended to out.
void spring_set_terms(const std::vector<Patch>& patches, const SpringSet& set, const Eigen::VectorXd& p,
                      bool weights, std::vector<SpringTerm>& out);

// Terms of all live springs at coordinates p (global).
std::vector<SpringTerm> spring_terms(const std::vector<Patch>& patches, const std::vector<Spring>& springs,
                                     const Eigen::VectorXd& p, bool weights);

// y += c Σ B x  and  f += c Σ load (global vectors).
void apply_springs(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                   const Eigen::VectorXd& x, Eigen::VectorXd& y);
void add_spring_loads(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                      Eigen::VectorXd& f);
void add_spring_diagonal(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                         Eigen::VectorXd& d);
void add_spring_point_blocks(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                             std::vector<Eigen::Matrix4d>& blocks);
void add_spring_triplets(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                         std::vector<Eigen::Triplet<double>>& trip);
// Σ ½ k |d - s|² at the state the terms were built.
double spring_energy(const std::vector<SpringTerm>& terms);

}  // namespace dnurbs
