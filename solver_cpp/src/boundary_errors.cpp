// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/boundary_errors.hpp"

#include <algorithm>
#include <cmath>

#include "dnurbs/surface_projection.hpp"

namespace dnurbs {

namespace {

using Eigen::Vector3d;

// Below this length a vector is not normalized: FreeCAD refuses null vectors.
constexpr double kTiny = 1e-14;

// v / |v| into out; false for a (nearly) null v.
bool unit(const Vector3d& v, Vector3d& out) {
    const double length = v.norm();
    if (!(length >= kTiny)) return false;
    out = v / length;
    return true;
}

// kappa = II(w, w) / I(w, w) of d along the tangent w, II signed by `normal`;
// false where I is singular or w has no tangential part.
bool normal_curvature(const SurfaceDerivatives& d, const Vector3d& w, const Vector3d& normal, double& kappa) {
    const double e = d.su.dot(d.su), f = d.su.dot(d.sv), g = d.sv.dot(d.sv);
    const double p = d.su.dot(w), q = d.sv.dot(w);
    const double det = e * g - f * f;
    if (det == 0.0) return false;
    // w = a S_u + b S_v, solved from the first fundamental form
    const double a = (g * p - f * q) / det, b = (e * q - f * p) / det;
    const double first = a * a * e + 2 * a * b * f + b * b * g;
    if (first == 0.0) return false;
    const double second = a * a * d.suu.dot(normal) + 2 * a * b * d.suv.dot(normal) + b * b * d.svv.dot(normal);
    kappa = second / first;
    return std::isfinite(kappa);
}

// The errors of one side: v = 0 against face 0, v = 1 against face 1.
bool side_error(const BSplineSurface& blend, double t, int side, const BoundaryCheck& check, BoundaryError& worst) {
    const AnalyticSurface& face = *check.face[side];
    const SurfaceDerivatives b = blend.derivatives(t, double(side));
    const Eigen::Vector2d uv = foot_parameters(face, b.s);
    const SurfaceDerivatives f = face.derivatives(uv[0], uv[1]);
    Vector3d n_face, n_blend;
    if (!unit(f.su.cross(f.sv), n_face) || !unit(b.su.cross(b.sv), n_blend)) return false;
    n_face *= face.sign();
    if (n_blend.dot(n_face) < 0) n_blend = -n_blend;
    worst.gap = std::max(worst.gap, (b.s - f.s).norm());
    worst.angle = std::max(worst.angle, std::atan2(n_blend.cross(n_face).norm(), n_blend.dot(n_face)));
    if (!check.g2) return true;
    Vector3d across;
    double k_face = 0, k_blend = 0;
    if (!unit(n_face.cross(b.su), across) || !normal_curvature(f, across, n_face, k_face) ||
        !normal_curvature(b, across, n_blend, k_blend))
        return false;
    worst.r_dk = std::max(worst.r_dk, check.radius * std::abs(k_face + check.offset - k_blend));
    return true;
}

}  // namespace

BoundaryError boundary_error(const BSplineSurface& blend, double t, const BoundaryCheck& check) {
    BoundaryError worst;
    worst.ok = side_error(blend, t, 0, check, worst) && side_error(blend, t, 1, check, worst);
    return worst;
}

std::vector<BoundaryError> boundary_errors(const BSplineSurface& blend, const std::vector<double>& t,
                                           const BoundaryCheck& check) {
    std::vector<BoundaryError> out;
    out.reserve(t.size());
    for (double tk : t) out.push_back(boundary_error(blend, tk, check));
    return out;
}

}  // namespace dnurbs
