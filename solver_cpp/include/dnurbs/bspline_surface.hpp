// SPDX-License-Identifier: GPL-3.0-or-later
// A tensor-product B-spline surface, rational or not, open or periodic in
// either direction, in OpenCASCADE's numbering (Geom_BSplineSurface): poles
// P_ij (i along u, j along v), weights w_ij > 0, and per direction the flat
// knots of the solver convention (basis.hpp), so that the point (u, v) here
// is the point (u, v) of the FreeCAD face's Part.BSplineSurface.
//
//   S(u, v) = A / W,   A = sum N_i(u) M_j(v) w_ij P_ij,   W = sum N_i M_j w_ij
//
// Outside an open direction's domain the end span's polynomial is continued,
// as OpenCASCADE evaluates there; a periodic direction is wrapped.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/basis.hpp"

namespace dnurbs {

// One direction's basis.  Up to KnotVector::kMaxDegree it is the core's
// KnotVector (open or periodic); above (corner patches are of degree 11) an
// open knot vector of degree up to kMaxDegree here, whose functions come from
// the lower degrees' (Cox-de Boor, eq. 2.5, and the derivative formula, eq. 2.7,
// of The NURBS Book).
class SplineDirection {
public:
    static constexpr int kMaxDegree = 25;  // OpenCASCADE's limit

    // knots: flat, solver convention; n poles.  Throws InvalidArgument on bad
    // input, and for a periodic direction above KnotVector::kMaxDegree.
    SplineDirection(const std::vector<double>& knots, int degree, int n, bool periodic);

    int degree() const { return p_; }
    int count() const { return n_; }
    // ders(k, r) = d^k N_{b+r} / du^k (k <= order, r <= degree), rows above
    // `order` zero; returns b, the basis index of column 0 (pole_of(b + r)).
    int evaluate(double u, int order, Eigen::Matrix<double, 3, kMaxDegree + 1>& ders) const;
    int pole_of(int b) const { return small_ ? basis_.pole_of(b) : b; }

private:
    int span_of(double u) const;  // open, high degree: the non-empty span holding u

    bool small_;
    KnotVector basis_;        // small_
    std::vector<double> t_;   // !small_: the open knot vector
    int p_, n_;
};

class BSplineSurface {
public:
    // poles: (nu * nv, 3), row i * nv + j = P_ij (v index fastest, as
    // Part.BSplineSurface.getPoles() nests them); weights: (nu * nv,) in the
    // same order.  Throws InvalidArgument for sizes that do not match the
    // directions' pole counts, non-finite poles, or weights not finite > 0.
    BSplineSurface(SplineDirection u, SplineDirection v, const Eigen::Matrix<double, Eigen::Dynamic, 3>& poles,
                   const Eigen::VectorXd& weights);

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
    SplineDirection u_, v_;
    int nv_ = 0;
    // homogeneous poles (w x, w y, w z, w), row i * nv + j
    Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> pw_;
    bool rational_ = false;
};

}  // namespace dnurbs
