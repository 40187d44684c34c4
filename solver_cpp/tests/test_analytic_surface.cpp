// SPDX-License-Identifier: GPL-3.0-or-later
// Elementary surfaces: derivatives and the outward normal's derivatives against
// central differences of the values, for right- and left-handed frames; bad
// descriptions rejected.  (Agreement with FreeCAD's evaluation is tested from
// Python: tests/geometry/test_analytic_surface.py.)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/errors.hpp"

using namespace dnurbs;
using Eigen::Vector3d;

namespace {

struct Frame3 {
    Vector3d o, x, y, z;
};

// A rotated frame; `left` flips Y (X x Y = -Z), as on a mirrored solid.
Frame3 frame(bool left) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    return {Vector3d(3, -2, 5), r.col(0), left ? Vector3d(-r.col(1)) : Vector3d(r.col(1)), r.col(2)};
}

std::vector<AnalyticSurface> surfaces(bool left, double sign) {
    const Frame3 f = frame(left);
    return {AnalyticSurface(SurfaceKind::Plane, f.o, f.x, f.y, f.z, 0, 0, sign),
            AnalyticSurface(SurfaceKind::Cylinder, f.o, f.x, f.y, f.z, 3, 0, sign),
            AnalyticSurface(SurfaceKind::Cone, f.o, f.x, f.y, f.z, 4, -0.54, sign),
            AnalyticSurface(SurfaceKind::Sphere, f.o, f.x, f.y, f.z, 2.5, 0, sign),
            AnalyticSurface(SurfaceKind::Torus, f.o, f.x, f.y, f.z, 5, 1.5, sign)};
}

}  // namespace

TEST(AnalyticSurface, DerivativesAgainstDifferences) {
    const double h = 1e-5;
    for (bool left : {false, true})
        for (const AnalyticSurface& s : surfaces(left, 1.0))
            for (double u : {-2.1, 0.3, 4.0})
                for (double v : {-0.9, 0.2, 1.1}) {
                    const SurfaceDerivatives d = s.derivatives(u, v);
                    const SurfaceDerivatives up = s.derivatives(u + h, v), um = s.derivatives(u - h, v);
                    const SurfaceDerivatives vp = s.derivatives(u, v + h), vm = s.derivatives(u, v - h);
                    EXPECT_LT((d.su - (up.s - um.s) / (2 * h)).norm(), 1e-8);
                    EXPECT_LT((d.sv - (vp.s - vm.s) / (2 * h)).norm(), 1e-8);
                    EXPECT_LT((d.suu - (up.su - um.su) / (2 * h)).norm(), 1e-8);
                    EXPECT_LT((d.suv - (vp.su - vm.su) / (2 * h)).norm(), 1e-8);
                    EXPECT_LT((d.suv - (up.sv - um.sv) / (2 * h)).norm(), 1e-8);
                    EXPECT_LT((d.svv - (vp.sv - vm.sv) / (2 * h)).norm(), 1e-8);
                }
}

TEST(AnalyticSurface, NormalFrameAgainstDifferences) {
    const double h = 1e-6;
    for (bool left : {false, true})
        for (double sign : {1.0, -1.0})
            for (const AnalyticSurface& s : surfaces(left, sign)) {
                OrientedFrame f, up, um, vp, vm;
                const double u = 0.4, v = 0.3;
                ASSERT_TRUE(s.frame(u, v, f) && s.frame(u + h, v, up) && s.frame(u - h, v, um) &&
                            s.frame(u, v + h, vp) && s.frame(u, v - h, vm));
                EXPECT_NEAR(f.n.norm(), 1.0, 1e-15);
                EXPECT_NEAR(f.n.dot(sign * f.su.cross(f.sv).normalized()), 1.0, 1e-15);
                EXPECT_LT((f.nu - (up.n - um.n) / (2 * h)).norm(), 1e-8);
                EXPECT_LT((f.nv - (vp.n - vm.n) / (2 * h)).norm(), 1e-8);
            }
}

TEST(AnalyticSurface, NoFrameAtPoleOrApex) {
    const Frame3 f = frame(false);
    OrientedFrame out;
    EXPECT_FALSE(AnalyticSurface(SurfaceKind::Sphere, f.o, f.x, f.y, f.z, 2, 0, 1).frame(0.3, M_PI / 2, out));
    EXPECT_FALSE(AnalyticSurface(SurfaceKind::Cone, f.o, f.x, f.y, f.z, 0, 0.5, 1).frame(0.3, 0.0, out));
}

TEST(AnalyticSurface, RejectsBadDescriptions) {
    const Frame3 f = frame(false);
    const double nan = std::nan("");
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Cylinder, f.o, f.x, 2 * f.y, f.z, 1, 0, 1), InvalidArgument);
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Cylinder, f.o, f.x, f.y, f.x, 1, 0, 1), InvalidArgument);
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Sphere, f.o, f.x, f.y, f.z, nan, 0, 1), InvalidArgument);
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Cone, f.o, f.x, f.y, f.z, 1, M_PI / 2, 1), InvalidArgument);
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Torus, f.o, f.x, f.y, f.z, 3, 0, 1), InvalidArgument);
    EXPECT_THROW(AnalyticSurface(SurfaceKind::Plane, f.o, f.x, f.y, f.z, 0, 0, 0.5), InvalidArgument);
    // a plane needs no Z
    EXPECT_NO_THROW(AnalyticSurface(SurfaceKind::Plane, f.o, f.x, f.y, Vector3d::Zero(), 0, 0, -1));
}
