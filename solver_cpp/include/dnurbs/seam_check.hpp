// SPDX-License-Identifier: GPL-3.0-or-later
// Continuity across one seam edge between two faces, measured as the
// independent checker measures it (DNurbsWorkbench/geometry/continuity.py,
// seam_continuity), for the runtime validation of a rounded solid.
//
// At each sample point x_k of the edge (unit tangent t_k) both faces' feet are
// found from the edge's own curve on the face (start (u, v)), else from the
// previous foot; then
//   gap    |foot_a - foot_b|                                  (mm)
//   angle  atan2(|n_a x n_b|, n_a . n_b)                       (degrees)
//   kappa  II(d, d) / I(d, d), d = n_a x t, on each face       (1/mm)
// n = S_u x S_v / |S_u x S_v| turned by the face's orientation sign.  Once the
// normals differ by more than the smooth limit anywhere (cos below
// smooth_cos) the seam is sharp: the curvature is not compared from there on
// and none is reported.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dnurbs/foot_point.hpp"

namespace dnurbs {

struct SeamSide {
    FaceSurface surface;
    double sign;  // +1, or -1 on a Reversed face
};

// n samples: points, tangents (n, 3); starts_a, starts_b (n, 2) the (u, v) of
// the edge's curve on face a / b at the sample's edge parameter.
struct SeamSamples {
    Eigen::Matrix<double, Eigen::Dynamic, 3> points, tangents;
    Eigen::Matrix<double, Eigen::Dynamic, 2> starts_a, starts_b;
};

enum class SeamStatus {
    Measured,
    NoFoot,      // the projection did not converge from the starts given
    Degenerate,  // S_u x S_v (nearly) vanishes: the checker's own rule decides there
    NonFinite,   // a number came out NaN or infinite
};

struct SeamMeasure {
    SeamStatus status = SeamStatus::Measured;
    int sample = -1;  // where a status other than Measured arose
    double gap = 0, angle = 0, dk = 0;
    bool smooth = true;
    std::vector<double> kappa_a, kappa_b;  // per sample; empty on a sharp seam
};

// Throws InvalidArgument for samples of mismatched sizes, no samples, or
// non-finite input.
SeamMeasure measure_seam(const SeamSide& a, const SeamSide& b, const SeamSamples& samples, double smooth_cos);

// kappa = II(w, w) / I(w, w) of the direction d (3D, tangent to the surface)
// written as w = a S_u + b S_v by least squares; n gives the sign.
double normal_curvature(const SurfaceDerivatives& s, const Eigen::Vector3d& d, const Eigen::Vector3d& n);

}  // namespace dnurbs
