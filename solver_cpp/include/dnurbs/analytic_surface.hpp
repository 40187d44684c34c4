// SPDX-License-Identifier: GPL-3.0-or-later
// The elementary surfaces of OpenCASCADE (plane, cylinder, cone, sphere, torus)
// in OCCT's own parametrizations, so that a point (u, v) here is the point
// (u, v) of the FreeCAD face's Surface:
//   plane     O + u X + v Y
//   cylinder  O + R (cos u X + sin u Y) + v Z
//   cone      O + (R + v sin a) (cos u X + sin u Y) + v cos a Z
//   sphere    O + R cos v (cos u X + sin u Y) + R sin v Z
//   torus     O + (R + r cos v) (cos u X + sin u Y) + r sin v Z
// X, Y, Z are unit and orthogonal but need not be right-handed (a mirrored
// solid's surfaces are not); the frame is taken as given.  `sign` (+1 / -1)
// turns S_u x S_v into the solid's outward normal (-1 on a Reversed face), as
// geometry/oriented_surface.py does.
#pragma once
#include <Eigen/Dense>

namespace dnurbs {

enum class SurfaceKind { Plane, Cylinder, Cone, Sphere, Torus };

// Value and derivatives up to order 2 at one (u, v).
struct SurfaceDerivatives {
    Eigen::Vector3d s, su, sv, suu, suv, svv;
};

// Point, outward unit normal n and its derivatives n_u, n_v.
struct OrientedFrame {
    Eigen::Vector3d s, n, su, sv, nu, nv;
};

// A point of the offset surface c = S - offset n and its derivatives, with
// the frame it comes from (OrientedSurface.offset_frame).
struct OffsetFrame {
    OrientedFrame f;
    Eigen::Vector3d c, cu, cv;
};

// The oriented frame of any parametric surface from its derivatives: false
// where |S_u x S_v| < 1e-14 (a pole or an apex).  sign (+1 / -1) turns
// S_u x S_v into the outward normal.  The formulas and their order are
// OrientedSurface.frame_vectors', so the C++ and Python paths agree to
// round-off on every surface kind.
bool oriented_frame(const SurfaceDerivatives& d, double sign, OrientedFrame& out);

// out.c = S - offset n and its derivatives from the frame out.f
// (OrientedSurface.offset_frame).
void fill_offset(double offset, OffsetFrame& out);

class AnalyticSurface {
public:
    // radius: R (unused for a plane); second: the torus' minor radius r or
    // the cone's semi-angle a (radians), unused otherwise.  Throws
    // InvalidArgument for non-finite values, axes that are not orthonormal,
    // R <= 0 (R == 0 allowed for a cone: its apex at v = 0), r <= 0,
    // |a| not in (0, pi/2) or sign not +-1.
    AnalyticSurface(SurfaceKind kind, const Eigen::Vector3d& origin, const Eigen::Vector3d& x,
                    const Eigen::Vector3d& y, const Eigen::Vector3d& z, double radius, double second,
                    double sign);

    SurfaceKind kind() const { return kind_; }
    double sign() const { return sign_; }
    // The description as given (the closed-form projections need the frame).
    const Eigen::Vector3d& origin() const { return o_; }
    const Eigen::Vector3d& x_axis() const { return x_; }
    const Eigen::Vector3d& y_axis() const { return y_; }
    const Eigen::Vector3d& z_axis() const { return z_; }
    double radius() const { return radius_; }
    double second() const { return second_; }

    SurfaceDerivatives derivatives(double u, double v) const;

    // False where S_u x S_v vanishes (|S_u x S_v| < 1e-14: a pole or an apex),
    // the point at which the Python frame raises "degenerate surface point".
    bool frame(double u, double v, OrientedFrame& out) const;
    // False where frame() is.
    bool offset_frame(double u, double v, double offset, OffsetFrame& out) const;

private:
    SurfaceKind kind_;
    Eigen::Vector3d o_, x_, y_, z_;
    double radius_, second_, sin_a_ = 0.0, cos_a_ = 1.0, sign_;
};

}  // namespace dnurbs
