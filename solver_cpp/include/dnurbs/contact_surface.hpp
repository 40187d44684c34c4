// SPDX-License-Identifier: GPL-3.0-or-later
// A face's surface as the rolling-ball solvers see it (ball_contact.hpp,
// corner_ball.hpp): an elementary surface (AnalyticSurface, which carries its
// orientation sign) or a B-spline surface with the face's orientation
// (OrientedBSpline).  The Newton systems need only the offset frame
// c = S - offset n, c_u, c_v with the frame it comes from.
//
// ContactSurface is a non-owning view: one predictable branch per evaluation,
// nothing virtual, so the analytic path keeps its speed (the evaluation itself
// costs some fifty times the branch).
#pragma once
#include <Eigen/Dense>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/bspline_surface.hpp"

namespace dnurbs {

class OrientedBSpline {
public:
    // sign: +1, or -1 on a Reversed face (throws InvalidArgument otherwise).
    OrientedBSpline(BSplineSurface surface, double sign);

    const BSplineSurface& surface() const { return s_; }
    double sign() const { return sign_; }

    // As AnalyticSurface's: false where |S_u x S_v| < 1e-14 (a collapsed
    // edge).  Outside an open direction's knot range the end spans are
    // continued, as OpenCASCADE's getDN evaluates there, so a Newton step that
    // leaves the parameter box sees the surface FreeCAD shows the Python path.
    bool frame(double u, double v, OrientedFrame& out) const;
    bool offset_frame(double u, double v, double offset, OffsetFrame& out) const;

private:
    BSplineSurface s_;
    double sign_;
};

class ContactSurface {
public:
    // Implicit: every AnalyticSurface call site of the solvers stays as it was.
    ContactSurface(const AnalyticSurface& s) : analytic_(&s) {}  // NOLINT(google-explicit-constructor)
    ContactSurface(const OrientedBSpline& s) : bspline_(&s) {}   // NOLINT(google-explicit-constructor)

    bool offset_frame(double u, double v, double offset, OffsetFrame& out) const {
        return analytic_ ? analytic_->offset_frame(u, v, offset, out) : bspline_->offset_frame(u, v, offset, out);
    }

private:
    const AnalyticSurface* analytic_ = nullptr;
    const OrientedBSpline* bspline_ = nullptr;
};

}  // namespace dnurbs
