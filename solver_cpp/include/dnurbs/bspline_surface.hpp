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
//
// The one B-spline surface evaluator of the core: the faces of the runtime
// seam check (seam_check.hpp, rational or not, from Part.BSplineSurface) and
// the blend nets of the build's sampling checks (boundary_errors.hpp, unit
// weights, degree 5 along the spine, periodic or not) both use it.  Equal
// weights take the polynomial path, without the quotient.
//
// Sums: OpenCASCADE's by default, sum N M P as it stands, so the seam check's
// feet (foot_point.hpp) follow the checker's FreeCAD evaluation step for step;
// or, with Sums::SpanRelative, over P - P_ref, P_ref the span's first pole.  The
// basis functions sum to one and their derivatives to zero, so that is the same
// surface, but its round-off scales with the span's size instead of the
// distance to the origin (the derivatives of a short span carry 1 / h
// factors): the blend checks, whose short spans are measured against 1e-7 mm
// and 1e-7 rad tolerances, sum so.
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
    enum class Sums { AsOpenCascade, SpanRelative };

    // poles: (nu * nv, 3), row i * nv + j = P_ij (v index fastest, as
    // Part.BSplineSurface.getPoles() nests them); weights: (nu * nv,) in the
    // same order.  Throws InvalidArgument for sizes that do not match the
    // directions' pole counts, non-finite poles, or weights not finite > 0.
    BSplineSurface(SplineDirection u, SplineDirection v, const Eigen::Matrix<double, Eigen::Dynamic, 3>& poles,
                   const Eigen::VectorXd& weights, Sums sums = Sums::AsOpenCascade);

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
    using Ders = Eigen::Matrix<double, 3, SplineDirection::kMaxDegree + 1>;
    // the sums a[k][l] = d^k/du^k d^l/dv^l sum N M q, k + l <= Order, over the
    // rows q of pw_ less `ref` (the order a compile-time bound: the sums stay
    // in registers)
    template <int Order>
    void sums(const Ders& nu, int bu, const Ders& nv, int bv, const Eigen::Vector4d& ref,
              Eigen::Vector4d (&a)[3][3]) const;
    Eigen::Vector4d reference(int bu, int bv) const;  // (P_ref, 0), or zero (AsOpenCascade)

    SplineDirection u_, v_;
    int nv_ = 0;
    // row i * nv + j: (P_ij, 1) when polynomial or summed span-relative
    // (rational: P_ij, w_ij; the weights applied in the sums), else the
    // homogeneous (w P, w)
    Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> pw_;
    bool rational_ = false;
    Sums sums_;
};

}  // namespace dnurbs
