// SPDX-License-Identifier: GPL-3.0-or-later
// Trimming of D-NURBS surfaces (§7.2). The material of a trimmed patch is the
// part of its parameter domain inside the outer trimming loop and outside
// every hole; its densities are zero elsewhere. A TrimRegion holds polygonal
// approximations of the loops (validated, oriented) and classifies points;
// trim_rule() builds an element's quadrature rule over the material only:
// elements wholly outside get an empty rule, elements wholly inside keep their
// Gauss rule, and elements cut by a loop are subdivided recursively (2 x 2
// subcells with Gauss rules, refined only where a loop passes) so that the
// integrals converge, which the paper's plain Gauss rule does not. At the
// finest level a cut cell is sampled point by point (the paper's rule), or
// integrated over its inside part: by slices (Gauss points along lines of
// one parameter, split where the lines cross a loop) or, where a loop turns
// back in both parameters, by a constrained triangulation of the clipped cell.
//
// CGAL is used only in trimming.cpp (exact predicates for the validation and
// the point location, constrained Delaunay triangulation of clipped cells).
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <vector>

namespace dnurbs {

class TrimRegion {
public:
    // loops: outer loop first, then holes; each (k, 2) polygon vertices
    // (u, v) in order, the closing vertex not repeated (a repeated one is
    // dropped). Any orientation: stored counter-clockwise for the outer loop,
    // clockwise for holes. domain: (2, 2), rows (u, v) of the lower and upper
    // corner of the parameter rectangle; vertices may lie up to `tol` outside.
    // Throws InvalidArgument naming the loop ("the outer loop", "hole 2")
    // when a loop has fewer than 3 vertices or no area, crosses or touches
    // itself or another loop, leaves the domain, or when a hole does not lie
    // inside the outer loop or lies inside another hole.
    TrimRegion(const std::vector<Eigen::MatrixXd>& loops, const Eigen::Matrix2d& domain, double tol);
    ~TrimRegion();
    TrimRegion(TrimRegion&&) noexcept;
    TrimRegion& operator=(TrimRegion&&) noexcept;

    int loop_count() const;
    Eigen::MatrixXd loop(int i) const;  // (k, 2), oriented
    double area() const;                // of the polygonal material region
    Eigen::Matrix2d domain() const;

    // +1 inside the material, -1 outside, 0 on a loop (exact predicates).
    int side(double u, double v) const;
    // side() of each row of points (k, 2) -> (k).
    Eigen::VectorXi sides(const Eigen::MatrixXd& points) const;
    // Does a loop enter the open box (lo, hi)?
    bool cuts(const double lo[2], const double hi[2]) const;

    struct Impl;
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

enum class LeafRule {
    Points,     // keep the Gauss points of a cut leaf cell that lie inside (§7.2)
    Slices,     // Gauss rules on the inside parts of lines across the cell
    Triangles,  // constrained Delaunay triangulation of the inside part
};

struct TrimRuleOptions {
    int nq[2] = {4, 4};        // Gauss points per direction in every (sub)cell
    int depth = 2;             // levels of 2 x 2 subdivision of cut cells
    LeafRule leaf = LeafRule::Slices;
    int triangle_degree = 8;   // total polynomial degree integrated exactly on triangles
    // Slices: extra levels allowed where a loop turns back in both
    // parameters inside a leaf (triangles below that).
    int extra_depth = 4;
};

struct TrimRule {
    Eigen::MatrixXd points;   // (k, 2) inside the box
    Eigen::VectorXd weights;  // (k) > 0: the measure of the material they stand for
    int status = -1;          // -1 wholly outside (empty), +1 wholly inside, 0 cut by a loop
    int cells = 0;            // subcells with a (full or sampled) Gauss rule
    int slices = 0;           // cut cells integrated by slices
    int triangles = 0;        // triangles of cut cells
};

// Rule of the box [lo, hi] (one element) over the material of `region`.
TrimRule trim_rule(const TrimRegion& region, const double lo[2], const double hi[2], const TrimRuleOptions& opt);

// Rules of many boxes (n, 4): rows (lo_u, lo_v, hi_u, hi_v); elements in parallel.
std::vector<TrimRule> trim_rules(const TrimRegion& region, const Eigen::MatrixXd& boxes,
                                 const TrimRuleOptions& opt, int threads);

}  // namespace dnurbs
