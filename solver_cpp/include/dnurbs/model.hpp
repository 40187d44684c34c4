// SPDX-License-Identifier: GPL-3.0-or-later
// A D-NURBS curve (dim 1), surface (dim 2) or volume (dim 3): a tensor-product
// NURBS whose control points and weights are the generalized coordinates p.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dnurbs/basis.hpp"
#include "dnurbs/derivs.hpp"

namespace dnurbs {

// The rational Jacobian J (eqs. 4–9) and its parametric derivatives at one
// parameter point, restricted to the control points whose basis functions do
// not vanish there. Column structure of J for control point i: N_i·I₃ for
// (x, y, z) and the 3-vector w_i = ∂s/∂w_i for the weight (§4.1).
struct LocalJacobian {
    int nterms = 0;                  // derivative terms (DerivTable order)
    std::vector<int> cp;             // (nloc) global control point indices
    Eigen::MatrixXd R;               // (nloc, nterms): ∂^δ N_i, position coefficients
    Eigen::MatrixXd Wc;              // (nloc, 3*nterms): column 3δ+x = x of ∂^δ w_i
    Eigen::Matrix<double, Eigen::Dynamic, 3> s;  // (nterms, 3): ∂^δ s
    int nloc() const { return int(cp.size()); }
    // Sizes for nl local points and nt terms; storage is kept when they match
    // (every quadrature point of a step asks for the same).
    void shape(int nl, int nt) {
        nterms = nt;
        cp.resize(size_t(nl));
        if (R.rows() != nl || R.cols() != nt) R.resize(nl, nt);
        if (Wc.rows() != nl || Wc.cols() != 3 * nt) Wc.resize(nl, 3 * nt);
    }
};

// Non-rational tensor basis at a point: per parameter, its span and the
// derivatives of the p+1 non-zero 1-D functions (rows: order 0..2).
struct PointBasis {
    int span[3] = {0, 0, 0};
    Eigen::Matrix<double, 3, KnotVector::kMaxDegree + 1> ders[3];
};

class Model {
public:
    // p: (4 * ncp) generalized coordinates [x, y, z, w] per control point,
    // control points row-major (last parameter's index fastest).
    Model(std::vector<KnotVector> bases, Eigen::VectorXd p);

    int dim() const { return int(bases_.size()); }
    const KnotVector& basis(int d) const { return bases_[size_t(d)]; }
    int count(int d) const { return bases_[size_t(d)].count(); }
    int ncp() const { return ncp_; }
    int ndof() const { return 4 * ncp_; }
    int nloc() const;  // control points influencing one point: Π (p_d + 1)

    const Eigen::VectorXd& p() const { return p_; }
    void set_p(const Eigen::VectorXd& p);  // validates size, finiteness, w > 0

    // Basis at a parametric point (params: dim values; periodic ones wrapped).
    void point_basis(const double* params, PointBasis& out) const;
    // Local Jacobian from a point basis and coordinates p (4*ncp), terms of
    // order <= max_order.
    void local_jacobian(const PointBasis& b, const Eigen::VectorXd& p, int max_order,
                        LocalJacobian& out) const;
    void local_jacobian(const double* params, int max_order, LocalJacobian& out) const;

    // ∂^δ s for all terms of order <= max_order: (nterms, 3).
    Eigen::MatrixXd evaluate(const double* params, int max_order) const;
    // Dense 3 x ndof Jacobian of term `term` (tests and inspection only).
    Eigen::MatrixXd dense_jacobian(const double* params, int term) const;

private:
    // Surfaces to order 2 (the hot path of every surface step): surface_jacobian.cpp.
    static bool surface_order2_layout();
    void surface_jacobian(const PointBasis& b, const Eigen::VectorXd& p, LocalJacobian& out) const;

    std::vector<KnotVector> bases_;
    int ncp_ = 0;
    Eigen::VectorXd p_;
};

void check_coordinates(const Eigen::VectorXd& p, int ncp);

}  // namespace dnurbs
