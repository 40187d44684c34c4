// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/surface_projection.hpp"

#include <cmath>

namespace dnurbs {

namespace {

constexpr double kTwoPi = 2 * M_PI;

// An angle of atan2 into [0, 2 pi), round-off below zero to zero (ElSLib's).
double full_turn(double a) {
    if (a < -1e-16) return a + kTwoPi;
    return a < 0 ? 0.0 : a;
}

double cone_u(double x, double y, double z, double radius, double angle) {
    if (x == 0.0 && y == 0.0) return 0.0;
    // past the apex the nearest generatrix is the opposite one
    if (-radius > z * std::tan(angle)) return full_turn(std::atan2(-y, -x));
    return full_turn(std::atan2(y, x));
}

double torus_u(double x, double y, double z, double major, double minor) {
    double u = std::atan2(y, x);
    if (major < minor) {
        // a self-intersecting torus: the point may lie nearer the opposite meridian
        const double c = std::cos(u), s = std::sin(u), z2 = z * z, r2 = minor * minor;
        const double xm = x - major * c, ym = y - major * s, xp = x + major * c, yp = y + major * s;
        const double d1 = std::abs(xm * xm + ym * ym + z2 - r2), d2 = std::abs(xp * xp + yp * yp + z2 - r2);
        if (d2 < d1) u += M_PI;
    }
    return full_turn(u);
}

}  // namespace

Eigen::Vector2d foot_parameters(const AnalyticSurface& s, const Eigen::Vector3d& point) {
    const Eigen::Vector3d d = point - s.origin();
    const double x = d.dot(s.x_axis()), y = d.dot(s.y_axis()), z = d.dot(s.z_axis());
    switch (s.kind()) {
    case SurfaceKind::Plane:
        return {x, y};
    case SurfaceKind::Cylinder:
        return {full_turn(std::atan2(y, x)), z};
    case SurfaceKind::Cone: {
        const double a = s.second(), u = cone_u(x, y, z, s.radius(), a);
        return {u, std::sin(a) * (x * std::cos(u) + y * std::sin(u) - s.radius()) + std::cos(a) * z};
    }
    case SurfaceKind::Sphere: {
        const double l = std::sqrt(x * x + y * y);
        if (l < 1e-300) return {0.0, z > 0 ? M_PI / 2 : -M_PI / 2};
        return {full_turn(std::atan2(y, x)), std::atan(z / l)};
    }
    case SurfaceKind::Torus: {
        const double u = torus_u(x, y, z, s.radius(), s.second());
        const double rho = x * std::cos(u) + y * std::sin(u) - s.radius();
        if (rho == 0.0 && z == 0.0) return {u, 0.0};
        return {u, full_turn(std::atan2(z, rho))};
    }
    }
    return {x, y};
}

}  // namespace dnurbs
