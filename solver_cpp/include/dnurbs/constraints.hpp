// SPDX-License-Identifier: GPL-3.0-or-later
// Geometric constraints on the generalized coordinates of one or more patches
// (§5.2–5.3). Linear ones, A p + b = 0 (eq. 20), are reduced to
// p = G q + q0 (eq. 21); point and normal constraints are linear while the
// weights they involve are frozen and nonlinear (Baumgarte, eqs. 25–27)
// otherwise.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "dnurbs/physics.hpp"

namespace dnurbs {

struct LinearRow {
    std::vector<std::pair<int, double>> entries;  // (global dof, coefficient)
    double b = 0.0;                              // row: Σ a p + b = 0
    int label = 0;
};

// s^(δ)(params) = target (kind Point), or s_u·n = s_v·n = 0 (kind Normal),
// at a parametric point of one patch.
struct GeometricConstraint {
    enum Kind { Point, Normal } kind = Point;
    int patch = 0;
    double params[3] = {0, 0, 0};
    Eigen::Vector3d vector = Eigen::Vector3d::Zero();  // target point or normal
    int label = 0;
};

struct Reduction {
    SparseMatrix G;              // (N, M) eq. (21)
    Eigen::VectorXd q0;          // (N)
    std::vector<int> free_dofs;  // (M): column j of G is the unit vector of free_dofs[j] plus dependents
    int redundant = 0;           // rows dropped as linear combinations of others
    double residual = 0.0;       // max |A p + b| of the reduced set (least squares)
    std::vector<int> violated;   // labels of rows not met (least-squares mode)
};

class Constraints {
public:
    int add_label(const std::string& text);
    std::string label(int id) const {
        if (id >= 0 && id < int(labels_.size())) return labels_[size_t(id)];
        return id == -1 ? "frozen weight" : "constraint #" + std::to_string(id);
    }

    void add_row(LinearRow row) { rows_.push_back(std::move(row)); }
    void add_geometric(GeometricConstraint g) { geometric_.push_back(g); }
    const std::vector<LinearRow>& rows() const { return rows_; }
    // Every weight held at its value (c.fix_weights()): point and normal
    // constraints then become linear.
    bool weights_fixed = false;
    const std::vector<GeometricConstraint>& geometric() const { return geometric_; }
    void clear() {
        rows_.clear();
        geometric_.clear();
    }

    // Rows of a geometric constraint linearized at the patches' coordinates p
    // with the weights frozen (positions only).
    static std::vector<LinearRow> frozen_rows(const std::vector<Patch>& patches, const Eigen::VectorXd& p,
                                              const GeometricConstraint& g);
    // C(p) and its Jacobian C_p (rows, N) for the Baumgarte scheme.
    // positions_only: C_p restricted to the positions (the multipliers then
    // act on positions; weights follow the other forces).
    static void evaluate(const std::vector<Patch>& patches, const Eigen::VectorXd& p,
                         const GeometricConstraint& g, Eigen::VectorXd& C,
                         std::vector<LinearRow>& Cp, bool positions_only = false);

    // Reduce `rows` (eq. 21). Throws InvalidArgument naming the inconsistent
    // constraints unless least_squares is set.
    Reduction reduce(int ndof, const std::vector<LinearRow>& rows, bool least_squares) const;

private:
    std::vector<LinearRow> rows_;
    std::vector<GeometricConstraint> geometric_;
    std::vector<std::string> labels_;
};

}  // namespace dnurbs
