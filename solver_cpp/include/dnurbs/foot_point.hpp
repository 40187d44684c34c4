// SPDX-License-Identifier: GPL-3.0-or-later
// A face's surface as the seam measurement sees it (an elementary surface or a
// B-spline surface) and the orthogonal projection of a point onto it.
//
// The projection is the one of the independent checker
// (DNurbsWorkbench/geometry/continuity.py, _Projector._newton), step for step:
// Gauss-Newton on |S(u, v) - x|^2 from a start (u, v), each step halved until
// the distance falls (so it ends at a minimum, never at a saddle), done when a
// step moves the point by less than 1e-12 (1 + |x|) mm; a start already that
// close to x is the foot.  Both then find the same foot to round-off.
//
// Why beside surface_projection.hpp (closed-form feet on elementary surfaces,
// ElSLib's, used by the blend checks of boundary_errors.hpp): the seam check
// (seam_check.hpp) must reproduce the checker, which iterates on every face,
// B-spline faces included, from the edge's own curve on the face; the closed
// form would agree only to the iteration's tolerance and has no B-spline case.
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/bspline_surface.hpp"

namespace dnurbs {

class FaceSurface {
public:
    explicit FaceSurface(const AnalyticSurface& s) : analytic_(&s) {}
    explicit FaceSurface(const BSplineSurface& s) : bspline_(&s) {}

    // S and its derivatives up to `order` (0, 1 or 2); entries above it untouched.
    void evaluate(double u, double v, int order, SurfaceDerivatives& out) const;

private:
    const AnalyticSurface* analytic_ = nullptr;
    const BSplineSurface* bspline_ = nullptr;
};

struct FootPoint {
    double u = 0, v = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

// Foot of x on s from the start (u, v); false where the iteration meets a
// singular first fundamental form or stops off the surface (distance above
// 1e-9 (1 + |x|) mm), where the checker raises ArithmeticError.
bool foot_point(const FaceSurface& s, const Eigen::Vector3d& x, double u, double v, FootPoint& out);

}  // namespace dnurbs
