// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/seam_check.hpp"

#include <algorithm>
#include <cmath>

#include "dnurbs/errors.hpp"

namespace dnurbs {

namespace {

// One face's side of the seam: the previous foot is the second start.
struct Side {
    explicit Side(const SeamSide& f) : face(f) {}
    const SeamSide& face;
    bool has_previous = false;
    double u = 0, v = 0;
    FootPoint foot;
    SurfaceDerivatives d;
    Eigen::Vector3d n;
};

SeamStatus project(Side& side, const Eigen::Vector3d& x, const Eigen::Vector2d& start) {
    if (!foot_point(side.face.surface, x, start[0], start[1], side.foot) &&
        !(side.has_previous && foot_point(side.face.surface, x, side.u, side.v, side.foot)))
        return SeamStatus::NoFoot;
    side.has_previous = true;
    side.u = side.foot.u;
    side.v = side.foot.v;
    side.face.surface.evaluate(side.u, side.v, 2, side.d);
    // where S_u and S_v are nearly parallel (sine below 1e-7, OpenCASCADE's
    // CSLib::Normal threshold) the checker asks Face.normalAt's higher-order rule
    const Eigen::Vector3d normal = side.d.su.cross(side.d.sv);
    const double length = normal.norm();
    if (!(length > 1e-7 * side.d.su.norm() * side.d.sv.norm())) return SeamStatus::Degenerate;
    side.n = normal * (side.face.sign / length);
    return SeamStatus::Measured;
}

void check_samples(const SeamSamples& s) {
    const Eigen::Index n = s.points.rows();
    require(n > 0, "seam: no samples");
    require(s.tangents.rows() == n && s.starts_a.rows() == n && s.starts_b.rows() == n,
            "seam: points, tangents and starts must have one row per sample");
    require(s.points.allFinite() && s.tangents.allFinite() && s.starts_a.allFinite() && s.starts_b.allFinite(),
            "seam: samples must be finite");
}

}  // namespace

double normal_curvature(const SurfaceDerivatives& s, const Eigen::Vector3d& d, const Eigen::Vector3d& n) {
    // the checker's arithmetic, in its order
    const double e = s.su.dot(s.su), f = s.su.dot(s.sv), g = s.sv.dot(s.sv);
    const double du = s.su.dot(d), dv = s.sv.dot(d);
    const double det = e * g - f * f;
    const double a = (g * du - f * dv) / det;
    const double b = (e * dv - f * du) / det;
    const double first = a * a * e + 2 * a * b * f + b * b * g;
    const double second = a * a * s.suu.dot(n) + 2 * a * b * s.suv.dot(n) + b * b * s.svv.dot(n);
    return second / first;
}

SeamMeasure measure_seam(const SeamSide& a, const SeamSide& b, const SeamSamples& samples, double smooth_cos) {
    check_samples(samples);
    require(std::isfinite(smooth_cos) && std::abs(smooth_cos) <= 1, "seam: smooth_cos must be in [-1, 1]");
    require((a.sign == 1.0 || a.sign == -1.0) && (b.sign == 1.0 || b.sign == -1.0), "seam: signs must be +1 or -1");
    SeamMeasure m;
    Side sa(a), sb(b);
    auto fail = [&](SeamStatus s, int k) {
        m.status = s;
        m.sample = k;
        return m;
    };
    for (int k = 0; k < int(samples.points.rows()); ++k) {
        const Eigen::Vector3d x = samples.points.row(k).transpose();
        SeamStatus s = project(sa, x, samples.starts_a.row(k).transpose());
        if (s == SeamStatus::Measured) s = project(sb, x, samples.starts_b.row(k).transpose());
        if (s != SeamStatus::Measured) return fail(s, k);
        m.gap = std::max(m.gap, (sa.foot.point - sb.foot.point).norm());
        const double cos = sa.n.dot(sb.n);
        m.angle = std::max(m.angle, std::atan2(sa.n.cross(sb.n).norm(), cos) * (180.0 / M_PI));
        if (!m.smooth || cos < smooth_cos) {
            m.smooth = false;  // a sharp edge: no common tangent plane
            continue;
        }
        Eigen::Vector3d across = sa.n.cross(samples.tangents.row(k).transpose());
        const double length = across.norm();
        if (length != 0) across /= length;
        const double ka = normal_curvature(sa.d, across, sa.n), kb = normal_curvature(sb.d, across, sb.n);
        if (!std::isfinite(ka) || !std::isfinite(kb)) return fail(SeamStatus::NonFinite, k);
        m.kappa_a.push_back(ka);
        m.kappa_b.push_back(kb);
        m.dk = std::max(m.dk, std::abs(ka - kb));
    }
    if (!std::isfinite(m.gap) || !std::isfinite(m.angle)) return fail(SeamStatus::NonFinite, -1);
    if (!m.smooth) {
        m.kappa_a.clear();
        m.kappa_b.clear();
        m.dk = 0;
    }
    return m;
}

}  // namespace dnurbs
