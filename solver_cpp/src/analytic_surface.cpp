// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/analytic_surface.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"

namespace dnurbs {

namespace {

bool finite(const Eigen::Vector3d& a) { return a.allFinite(); }

}  // namespace

AnalyticSurface::AnalyticSurface(SurfaceKind kind, const Eigen::Vector3d& origin, const Eigen::Vector3d& x,
                                 const Eigen::Vector3d& y, const Eigen::Vector3d& z, double radius,
                                 double second, double sign)
    : kind_(kind), o_(origin), x_(x), y_(y), z_(z), radius_(radius), second_(second), sign_(sign) {
    require(finite(origin) && finite(x) && finite(y) && finite(z) && std::isfinite(radius) &&
                std::isfinite(second),
            "analytic surface: origin, axes and radii must be finite");
    require(sign == 1.0 || sign == -1.0, "analytic surface: sign must be +1 or -1");
    // The parametrizations assume an orthonormal frame; a frame off by more
    // than round-off means the caller read the surface wrongly.
    const double tol = 1e-9;
    const bool unit = std::abs(x.norm() - 1) < tol && std::abs(y.norm() - 1) < tol;
    const bool square = std::abs(x.dot(y)) < tol;
    require(unit && square, "analytic surface: X and Y must be orthonormal");
    if (kind != SurfaceKind::Plane)
        require(std::abs(z.norm() - 1) < tol && std::abs(x.dot(z)) < tol && std::abs(y.dot(z)) < tol,
                "analytic surface: X, Y and Z must be orthonormal");
    switch (kind) {
    case SurfaceKind::Plane:
        break;
    case SurfaceKind::Cone:
        require(radius >= 0, "analytic surface: cone radius must be >= 0");
        require(second != 0 && std::abs(second) < M_PI / 2, "analytic surface: cone semi-angle must be in (0, pi/2)");
        sin_a_ = std::sin(second);
        cos_a_ = std::cos(second);
        break;
    case SurfaceKind::Torus:
        require(second > 0, "analytic surface: torus minor radius must be > 0");
        [[fallthrough]];
    case SurfaceKind::Cylinder:
    case SurfaceKind::Sphere:
        require(radius > 0, "analytic surface: radius must be > 0");
        break;
    }
}

SurfaceDerivatives AnalyticSurface::derivatives(double u, double v) const {
    SurfaceDerivatives d;
    if (kind_ == SurfaceKind::Plane) {
        d.s = o_ + u * x_ + v * y_;
        d.su = x_;
        d.sv = y_;
        d.suu.setZero();
        d.suv.setZero();
        d.svv.setZero();
        return d;
    }
    // Every other kind turns a meridian (rho(v), h(v)) round Z: S = O + rho e + h Z
    // with e = cos u X + sin u Y, so S_u = rho e_u, S_uu = -rho e, S_uv = rho' e_u.
    const double cu = std::cos(u), su = std::sin(u);
    const Eigen::Vector3d e = cu * x_ + su * y_;
    const Eigen::Vector3d eu = cu * y_ - su * x_;
    double rho = 0, h = 0, rho_v = 0, h_v = 0, rho_vv = 0, h_vv = 0;
    switch (kind_) {
    case SurfaceKind::Cylinder:
        rho = radius_;
        h = v;
        h_v = 1;
        break;
    case SurfaceKind::Cone:
        rho = radius_ + v * sin_a_;
        h = v * cos_a_;
        rho_v = sin_a_;
        h_v = cos_a_;
        break;
    case SurfaceKind::Sphere: {
        const double cv = std::cos(v), sv = std::sin(v);
        rho = radius_ * cv;
        h = radius_ * sv;
        rho_v = -h;
        h_v = rho;
        rho_vv = -rho;
        h_vv = -h;
        break;
    }
    case SurfaceKind::Torus: {
        const double cv = std::cos(v), sv = std::sin(v);
        rho = radius_ + second_ * cv;
        h = second_ * sv;
        rho_v = -h;
        h_v = second_ * cv;
        rho_vv = -h_v;
        h_vv = -h;
        break;
    }
    case SurfaceKind::Plane:
        break;
    }
    d.s = o_ + rho * e + h * z_;
    d.su = rho * eu;
    d.sv = rho_v * e + h_v * z_;
    d.suu = -rho * e;
    d.suv = rho_v * eu;
    d.svv = rho_vv * e + h_vv * z_;
    return d;
}

bool oriented_frame(const SurfaceDerivatives& d, double sign, OrientedFrame& out) {
    const Eigen::Vector3d normal = d.su.cross(d.sv);
    const double length = normal.norm();
    if (!(length >= 1e-14)) return false;
    const double k = sign / length;
    out.s = d.s;
    out.su = d.su;
    out.sv = d.sv;
    out.n = normal * k;
    // derivative of the unit vector N/|N| is (N' - (N'.m) m) / |N|, N = S_u x S_v
    const Eigen::Vector3d dcross_u = d.suu.cross(d.sv) + d.su.cross(d.suv);
    const Eigen::Vector3d dcross_v = d.suv.cross(d.sv) + d.su.cross(d.svv);
    out.nu = (dcross_u - out.n * dcross_u.dot(out.n)) * k;
    out.nv = (dcross_v - out.n * dcross_v.dot(out.n)) * k;
    return true;
}

void fill_offset(double offset, OffsetFrame& out) {
    out.c = out.f.s - out.f.n * offset;
    out.cu = out.f.su - out.f.nu * offset;
    out.cv = out.f.sv - out.f.nv * offset;
}

bool AnalyticSurface::frame(double u, double v, OrientedFrame& out) const {
    return oriented_frame(derivatives(u, v), sign_, out);
}

bool AnalyticSurface::offset_frame(double u, double v, double offset, OffsetFrame& out) const {
    if (!frame(u, v, out.f)) return false;
    fill_offset(offset, out);
    return true;
}

}  // namespace dnurbs
