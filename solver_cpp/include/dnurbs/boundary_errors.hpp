// SPDX-License-Identifier: GPL-3.0-or-later
// How well a blend surface meets its two faces along its boundaries: the
// sampling checks of geometry/blend_patch.py (boundary_errors), batched over
// the spine parameters t_k for faces that are elementary surfaces.
//
// At u = t the boundary v = 0 lies on face 1 and v = 1 on face 2.  Per side:
//   x      = S(t, v) (bspline_surface.hpp), its foot point on the face (closed form,
//            surface_projection.hpp) and the face's outward unit normal n_f;
//   gap    = |x - foot|;
//   angle  = angle(n_b, n_f), n_b = S_u x S_v / |.| turned to agree with n_f;
//   r_dk   = radius |kappa_f(w) + offset - kappa_b(w)| (G2 only), w the unit
//            tangent n_f x S_u across the contact, kappa = II(w, w) / I(w, w)
//            the normal curvatures of the face (outward normal) and of the
//            blend (normal n_b).
// Each error is the larger of the two sides'.
#pragma once
#include <vector>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/bspline_surface.hpp"

namespace dnurbs {

struct BoundaryError {
    double gap = 0, angle = 0, r_dk = 0;
    // False where a normal or a tangent vanishes or a fundamental form is
    // singular: the Python check raises there, so it is left to it.
    bool ok = true;
};

struct BoundaryCheck {
    const AnalyticSurface* face[2];
    double offset = 0;   // added to the faces' normal curvature (ChainSource.ball_offset)
    double radius = 0;
    bool g2 = false;
};

BoundaryError boundary_error(const BSplineSurface& blend, double t, const BoundaryCheck& check);

// One BoundaryError per parameter of t.
std::vector<BoundaryError> boundary_errors(const BSplineSurface& blend, const std::vector<double>& t,
                                           const BoundaryCheck& check);

}  // namespace dnurbs
