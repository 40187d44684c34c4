// SPDX-License-Identifier: GPL-3.0-or-later
// Spatial queries for fitting D-NURBS surfaces to scattered data (§7.4):
// the nearest material point of a surface to each data point, found from the
// nearest of many surface samples (a CGAL kd-tree) and refined by a bounded
// Newton iteration on ½|s(u, v) - d|². CGAL stays inside spatial.cpp.
#pragma once
#include <Eigen/Dense>
#include <memory>

#include "dnurbs/model.hpp"

namespace dnurbs {

using RowMatrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrix2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
// Collocation rows, one point per row: a point's values are written (and the
// cell sums read) contiguously, and numpy gets them in C order without a copy.
using RowMatrixXi = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// kd-tree over a fixed point set.
class PointTree {
public:
    explicit PointTree(const RowMatrix3& points);  // (m, 3), m >= 1
    ~PointTree();
    PointTree(const PointTree&) = delete;
    PointTree& operator=(const PointTree&) = delete;

    int size() const;
    // For each query (n, 3): index of the nearest point and its squared distance.
    void nearest(const RowMatrix3& queries, Eigen::VectorXi& index, Eigen::VectorXd& dist2, int threads) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct ProjectionSettings {
    int samples[2] = {0, 0};     // sample grid for the kd-tree; 0 = 6 per knot span + 1 (at least 17)
    int max_iterations = 30;     // Newton iterations per point
    double tolerance = 1e-11;    // stop when a step moves less than this (relative to the domain)
    int threads = 1;
};

// Closest material points of a surface (dim 2) to points (n, 3).
struct SurfaceProjection {
    RowMatrix2 params;           // (n, 2) parameters (u, v) of the closest points
    RowMatrix3 foot;             // (n, 3) s(u, v)
    Eigen::VectorXd distance;    // (n) |d - s(u, v)|
    RowMatrix3 du, dv;           // (n, 3) s_u and s_v there
    Eigen::VectorXi bound;       // (n) 1: u on a bound of the domain, 2: v, 3: both (a corner)
    RowMatrixXi cp;              // (n, nloc) control points of the collocation row at (u, v)
    RowMatrixXd R;               // (n, nloc) rational basis values there (frozen weights)
    Eigen::VectorXi iterations;  // (n) Newton iterations used
    int not_converged = 0;       // points whose iteration hit max_iterations
};

// Regular sample grid of a surface: params (m, 2), points (m, 3), m = nu * nv.
void sample_surface(const Model& m, int nu, int nv, RowMatrix2& params, RowMatrix3& points);

// Newton projection of each point from its starting parameters (n, 2).
SurfaceProjection project_points(const Model& m, const RowMatrix3& points, const RowMatrix2& start,
                                 const ProjectionSettings& settings);

// Closest points: start each Newton iteration from the nearest surface sample
// (kd-tree) or from `previous` (n, 2) when that is closer; previous may be null.
SurfaceProjection closest_points(const Model& m, const RowMatrix3& points, const RowMatrix2* previous,
                                 const ProjectionSettings& settings);

// Points s(params) (n, 3) and the rational basis values there (frozen
// weights): cp (n, nloc) control point indices and R (n, nloc) values, one
// row of the collocation matrix per point.
void surface_points(const Model& m, const RowMatrix2& params, RowMatrix3& points, RowMatrixXi& cp,
                    RowMatrixXd& R);

// Per-cell sums of the spring fit's Gauss-Newton step (geometry/_fit_gauss_newton.py):
// for the data points of each knot-span cell (points sharing the control
// points of their collocation rows),
//   blocks = Σ_i (R_i R_iᵀ) ⊗ Q_i,   rhs = Σ_i R_i ⊗ Qy_i,   Q_i = a_i I₃ + b_i v_i v_iᵀ,
// with unknowns ordered 3 l + x (l the local control point, x the coordinate).
struct CellSums {
    Eigen::MatrixXi cp;  // (ncell, nloc) control points of each cell
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> blocks;  // (ncell, (3 nloc)²)
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rhs;     // (ncell, 3 nloc)
};

// cp, R (n, nloc): collocation rows (SurfaceProjection::cp, R); a, b (n);
// v, Qy (n, 3); ncp: number of control points (cp's values lie in [0, ncp));
// threads: cells are summed in parallel.
CellSums cell_sums(const Eigen::Ref<const RowMatrixXi>& cp, const Eigen::Ref<const RowMatrixXd>& R,
                   const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                   const Eigen::Ref<const RowMatrix3>& v, const Eigen::Ref<const RowMatrix3>& Qy, int ncp,
                   int threads = 1);

}  // namespace dnurbs
