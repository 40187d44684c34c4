// SPDX-License-Identifier: GPL-3.0-or-later
// A tensor-product B-spline surface, rational or not, open or periodic in
// either direction, in OpenCASCADE's numbering (Geom_BSplineSurface): poles
// P_ij (i along u, j along v), weights w_ij > 0, and one KnotVector per
// direction in the solver convention (basis.hpp), so that the point (u, v)
// here is the point (u, v) of the FreeCAD face's Part.BSplineSurface.
//
//   S(u, v) = A / W,   A = sum N_i(u) M_j(v) w_ij P_ij,   W = sum N_i M_j w_ij
//
// Outside an open direction's domain the end span's polynomial is continued,
// as OpenCASCADE evaluates there; a periodic direction is wrapped.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/basis.hpp"

namespace dnurbs {

class BSplineSurface {
public:
    // poles: (nu * nv, 3), row i * nv + j = P_ij (v index fastest, as
    // Part.BSplineSurface.getPoles() nests them); weights: (nu * nv,) in the
    // same order.  Throws InvalidArgument for sizes that do not match the
    // knot vectors' pole counts, non-finite poles, or weights not finite > 0.
    BSplineSurface(KnotVector u, KnotVector v, const Eigen::Matrix<double, Eigen::Dynamic, 3>& poles,
                   const Eigen::VectorXd& weights);

    const KnotVector& basis(int d) const { return d == 0 ? u_ : v_; }
    bool rational() const { return rational_; }

    // S and its partial derivatives up to `order` (0, 1 or 2) at (u, v); the
    // entries above `order` are left untouched.
    void evaluate(double u, double v, int order, SurfaceDerivatives& out) const;
    SurfaceDerivatives derivatives(double u, double v) const {
        SurfaceDerivatives d;
        evaluate(u, v, 2, d);
        return d;
    }

private:
    KnotVector u_, v_;
    int nv_ = 0;
    // homogeneous poles (w x, w y, w z, w), row i * nv + j
    Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> pw_;
    bool rational_ = false;
};

}  // namespace dnurbs
