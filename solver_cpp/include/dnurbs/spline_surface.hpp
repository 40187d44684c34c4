// SPDX-License-Identifier: GPL-3.0-or-later
// A non-rational tensor-product B-spline surface and its derivatives to order 2
// (the blend surfaces: built by interpolation or relaxation with unit weights).
// Knots follow the solver's convention (basis.hpp): u may be periodic, in
// OpenCASCADE's pole numbering, so a Part.BSplineSurface converts by copying.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/basis.hpp"

namespace dnurbs {

class SplineSurface {
public:
    using Poles = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

    // poles: (nu * nv, 3), the net row-major (v index fastest), nu = u.count(),
    // nv = v.count().  Throws InvalidArgument on a size mismatch or a
    // non-finite pole.
    SplineSurface(KnotVector u, KnotVector v, Poles poles);

    const KnotVector& u_basis() const { return u_; }
    const KnotVector& v_basis() const { return v_; }

    // S and its derivatives at (u, v); periodic u is wrapped, parameters past
    // an open end extrapolate the end span (as OpenCASCADE's evaluation does).
    SurfaceDerivatives derivatives(double u, double v) const;

private:
    KnotVector u_, v_;
    Poles poles_;
};

}  // namespace dnurbs
