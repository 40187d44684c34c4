// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/foot_point.hpp"

#include <cmath>

namespace dnurbs {

void FaceSurface::evaluate(double u, double v, int order, SurfaceDerivatives& out) const {
    if (bspline_) {
        bspline_->evaluate(u, v, order, out);
        return;
    }
    // the elementary surfaces are closed-form: all orders cost about the same
    out = analytic_->derivatives(u, v);
}

bool foot_point(const FaceSurface& s, const Eigen::Vector3d& x, double u, double v, FootPoint& out) {
    SurfaceDerivatives d;
    s.evaluate(u, v, 0, d);
    Eigen::Vector3d foot = d.s;
    Eigen::Vector3d r = foot - x;
    double dist = r.dot(r);
    const double scale = 1e-12 * (1.0 + x.norm());
    auto done = [&]() {
        out.u = u;
        out.v = v;
        out.point = foot;
        return true;
    };
    if (dist <= scale * scale) return done();  // the start is on the surface at x
    for (int it = 0; it < 30; ++it) {
        s.evaluate(u, v, 1, d);
        const double e = d.su.dot(d.su), f = d.su.dot(d.sv), g = d.sv.dot(d.sv);
        const double p = -r.dot(d.su), q = -r.dot(d.sv);
        const double det = e * g - f * f;
        if (det == 0.0) return false;
        const double du = (g * p - f * q) / det, dv = (e * q - f * p) / det;
        double step = 1.0, d_new = 0.0;
        bool descent = false;
        SurfaceDerivatives t;
        while (step > 1e-4) {
            s.evaluate(u + step * du, v + step * dv, 0, t);
            d_new = (t.s - x).dot(t.s - x);
            if (d_new < dist) {
                descent = true;
                break;
            }
            step *= 0.5;
        }
        if (!descent) break;  // no descent left: at the minimum
        u += step * du;
        v += step * dv;
        foot = t.s;
        r = foot - x;
        dist = d_new;
        if (step * (std::abs(du) * std::sqrt(e) + std::abs(dv) * std::sqrt(g)) < scale) return done();
    }
    // stopped without a tiny step: accept only a point that is (nearly) on the surface
    if (std::sqrt(dist) < 1e-9 * (1.0 + x.norm())) return done();
    return false;
}

}  // namespace dnurbs
