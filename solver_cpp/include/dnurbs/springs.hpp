// SPDX-License-Identifier: GPL-3.0-or-later
// Hookean springs from material points to targets in space (eq. 19), with a
// delta kernel or a Gaussian one spread over the parameter domain. A spring's
// generalized force is linear in p for fixed J:
//   f_p = k Jᵀ (d - s) = k Jᵀ d - (k JᵀJ) p,
// so integrators can treat its stiffness k JᵀJ implicitly.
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

// One spring's contribution over a set of control points of one patch.
struct SpringTerm {
    int patch = 0;
    std::vector<int> cp;     // (nloc)
    Blocks B;                // k JᵀJ (integrated for Gaussian kernels)
    Eigen::MatrixXd load;    // (nloc, 4) k Jᵀ d
    double energy_const = 0; // ½ k |d|² (integrated), for the spring energy
};

void validate_spring(const std::vector<Patch>& patches, const Spring& s);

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
void add_spring_triplets(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches, double c,
                         std::vector<Eigen::Triplet<double>>& trip);
// Σ ½ k |d - s|² = ½ pᵀBp - loadᵀp + const.
double spring_energy(const std::vector<SpringTerm>& terms, const std::vector<Patch>& patches,
                     const Eigen::VectorXd& p);

}  // namespace dnurbs
