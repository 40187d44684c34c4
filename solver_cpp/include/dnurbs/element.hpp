// SPDX-License-Identifier: GPL-3.0-or-later
// D-NURBS finite elements (§6.1): one per non-empty knot span (curve),
// span pair (surface) or span triple (volume). Each element knows its control
// points, its quadrature rule and, optionally, densities sampled per
// quadrature point. Trimming (§7.2) replaces an element's rule by one that
// samples only the material inside the trim, or empties it.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "dnurbs/model.hpp"

namespace dnurbs {

struct Element {
    int span[3] = {0, 0, 0};          // span index per parameter (extended knots)
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // parametric box
    std::vector<int> cp;              // (nloc) global control points, local tensor order
    Eigen::MatrixXd qp;               // (nqp, dim) quadrature points
    Eigen::VectorXd qw;               // (nqp) weights, including the box's measure
    std::vector<PointBasis> basis;    // (nqp) non-rational basis cache
    Eigen::MatrixXd density;          // (nqp, density_kinds) samples, or empty: uniform
    int nqp() const { return int(qw.size()); }
};

class ElementSet {
public:
    // nq: Gauss points per parameter (0 = degree + 2).
    ElementSet(const Model& model, std::array<int, 3> nq);

    std::vector<Element>& elements() { return elements_; }
    const std::vector<Element>& elements() const { return elements_; }
    int size() const { return int(elements_.size()); }
    int points_per_direction(int d) const { return nq_[size_t(d)]; }
    // True while every element has its tensor Gauss rule and uniform material.
    bool standard() const { return standard_; }

    // Replace element e's rule: points (k, dim) inside its box, weights (k).
    void set_rule(const Model& model, int e, const Eigen::MatrixXd& points, const Eigen::VectorXd& weights);
    // Densities sampled at element e's quadrature points: (nqp, density_kinds).
    void set_density(int e, const Eigen::MatrixXd& samples, int dim);
    // Multiply every quadrature weight by mask (n_elements, nqp) (0 = no material).
    void apply_mask(const std::vector<Eigen::VectorXd>& mask);

private:
    void fill_basis(const Model& model, Element& el);
    std::vector<Element> elements_;
    std::array<int, 3> nq_{{0, 0, 0}};
    bool standard_ = true;
};

}  // namespace dnurbs
