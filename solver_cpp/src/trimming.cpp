// SPDX-License-Identifier: GPL-3.0-or-later
// Trimmed D-NURBS quadrature (§7.2) on CGAL's exact predicates. This is the
// only translation unit that includes CGAL (slow to compile).
#include "dnurbs/trimming.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "dnurbs/errors.hpp"
#include "dnurbs/quadrature.hpp"

namespace dnurbs {
namespace internal {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;
using Rect = K::Iso_rectangle_2;

std::string loop_name(int i) { return i == 0 ? "the outer loop" : "hole " + std::to_string(i); }

std::string at(double u, double v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", u, v);
    return buf;
}
std::string at(const Point& p) { return at(p.x(), p.y()); }

struct Seg {
    Point a, b;
    int loop = 0;
    int index = 0;  // position in its loop (segment index from vertex index to the next)
    int prev = 0;   // the segment ending at a
};

// Where a path from `from` (known side) to `to` crosses the loops: the side
// of `to`, or 2 when the path meets a vertex or runs along a segment (the
// caller then classifies `to` directly).
int walk(const Point& from, int from_side, const Point& to, const std::vector<Seg>& segs,
         const std::vector<int>& ids) {
    int side = from_side;
    for (int id : ids) {
        const Seg& s = segs[size_t(id)];
        const CGAL::Orientation o_to = CGAL::orientation(s.a, s.b, to);
        const CGAL::Orientation o_from = CGAL::orientation(s.a, s.b, from);
        if (o_to == CGAL::COLLINEAR && CGAL::collinear_are_ordered_along_line(s.a, to, s.b)) return 0;
        if (o_from == CGAL::COLLINEAR && o_to == CGAL::COLLINEAR) return 2;
        if (o_from == CGAL::COLLINEAR && CGAL::collinear_are_ordered_along_line(s.a, from, s.b)) return 2;
        if (o_from == o_to || o_from == CGAL::COLLINEAR || o_to == CGAL::COLLINEAR) continue;
        const CGAL::Orientation o_a = CGAL::orientation(from, to, s.a);
        const CGAL::Orientation o_b = CGAL::orientation(from, to, s.b);
        if (o_a == CGAL::COLLINEAR || o_b == CGAL::COLLINEAR) return 2;
        if (o_a != o_b) side = -side;
    }
    return side;
}

// Liang–Barsky clipping of s to the closed box: parameters [t0, t1] of the
// part inside, and which box side (0 u-lo, 1 u-hi, 2 v-lo, 3 v-hi; -1 none)
// fixed each end. False if the segment misses the box.
bool clip(const Seg& s, const double lo[2], const double hi[2], double& t0, double& t1, int& e0, int& e1) {
    const double p0[2] = {s.a.x(), s.a.y()};
    const double d[2] = {s.b.x() - s.a.x(), s.b.y() - s.a.y()};
    t0 = 0.0, t1 = 1.0, e0 = -1, e1 = -1;
    for (int k = 0; k < 2; ++k) {
        const double bounds[2] = {lo[k], hi[k]};
        if (d[k] == 0.0) {
            if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
            continue;
        }
        for (int side = 0; side < 2; ++side) {
            const double t = (bounds[side] - p0[k]) / d[k];
            const bool entering = (side == 0) == (d[k] > 0);
            if (entering) {
                if (t > t0) t0 = t, e0 = 2 * k + side;
            } else if (t < t1) {
                t1 = t, e1 = 2 * k + side;
            }
        }
    }
    return t0 <= t1;
}

Point clipped_point(const Seg& s, double t, int edge, const double lo[2], const double hi[2]) {
    double x[2] = {s.a.x() + t * (s.b.x() - s.a.x()), s.a.y() + t * (s.b.y() - s.a.y())};
    if (t == 0.0) x[0] = s.a.x(), x[1] = s.a.y();
    if (t == 1.0) x[0] = s.b.x(), x[1] = s.b.y();
    if (edge >= 0) x[edge / 2] = edge % 2 ? hi[edge / 2] : lo[edge / 2];  // exactly on the box side
    for (int k = 0; k < 2; ++k) x[k] = std::min(hi[k], std::max(lo[k], x[k]));
    return Point(x[0], x[1]);
}

// The part of s inside the closed box, ends snapped onto the box sides;
// false if it is empty or a single point. t0, t1: its parameters on s.
bool piece(const Seg& s, const double lo[2], const double hi[2], Point& p0, Point& p1, double& t0, double& t1) {
    int e0, e1;
    if (!clip(s, lo, hi, t0, t1, e0, e1)) return false;
    p0 = clipped_point(s, t0, e0, lo, hi);
    p1 = clipped_point(s, t1, e1, lo, hi);
    return p0 != p1;
}

bool strictly_inside(const Point& p, const double lo[2], const double hi[2]) {
    return lo[0] < p.x() && p.x() < hi[0] && lo[1] < p.y() && p.y() < hi[1];
}

// Does s pass through the open box? A segment inside the closed box either
// runs along one side or has its relative interior in the open box, so the
// midpoint of the clipped part decides.
bool enters(const Seg& s, const double lo[2], const double hi[2]) {
    double t0, t1;
    int e0, e1;
    if (!clip(s, lo, hi, t0, t1, e0, e1) || !(t0 < t1)) return false;
    const double tm = 0.5 * (t0 + t1);
    const double m[2] = {s.a.x() + tm * (s.b.x() - s.a.x()), s.a.y() + tm * (s.b.y() - s.a.y())};
    return lo[0] < m[0] && m[0] < hi[0] && lo[1] < m[1] && m[1] < hi[1];
}

}  // namespace internal

using namespace internal;

struct TrimRegion::Impl {
    std::vector<std::vector<Point>> loops;
    std::vector<Seg> segs;
    double dom_lo[2] = {0, 0}, dom_hi[2] = {0, 0};
    double area = 0.0;
    // Uniform grid over the loops for point location: the side of each
    // cell's centre is known, a query walks from it across the cell's segments.
    double g0[2] = {0, 0}, gh[2] = {1, 1};
    int gn[2] = {1, 1};
    std::vector<std::vector<int>> cell_segs;
    std::vector<signed char> center_side;

    void build(const std::vector<Eigen::MatrixXd>& input, const Eigen::Matrix2d& domain, double tol);
    std::string domain_text() const {
        char buf[160];
        std::snprintf(buf, sizeof buf, "[%.9g, %.9g] x [%.9g, %.9g]", dom_lo[0], dom_hi[0], dom_lo[1], dom_hi[1]);
        return buf;
    }
    void read_loops(const std::vector<Eigen::MatrixXd>& input, const Eigen::Matrix2d& domain, double tol);
    void make_segments();
    void orient();
    void check_crossings() const;
    void check_nesting() const;
    void build_grid();

    int full_side(const Point& q) const;
    int side(const Point& q) const;
    double cell_lo(int k, int i) const { return g0[k] + i * gh[k]; }
    double cell_hi(int k, int i) const { return i + 1 == gn[k] ? g0[k] + gn[k] * gh[k] : g0[k] + (i + 1) * gh[k]; }
    int cell_index(int k, double x) const;
    Point center(int i, int j) const {
        return Point(0.5 * (cell_lo(0, i) + cell_hi(0, i)), 0.5 * (cell_lo(1, j) + cell_hi(1, j)));
    }
    // Segments that may meet the closed box (deduplicated).
    std::vector<int> candidates(const double lo[2], const double hi[2]) const;
};

void TrimRegion::Impl::read_loops(const std::vector<Eigen::MatrixXd>& input, const Eigen::Matrix2d& domain,
                                  double tol) {
    require(!input.empty(), "trim: at least one loop (the outer loop) is needed");
    require(std::isfinite(tol) && tol >= 0, "trim: the tolerance must be finite and >= 0");
    require(domain.allFinite() && domain(0, 0) < domain(1, 0) && domain(0, 1) < domain(1, 1),
            "trim: the parameter domain must be a non-empty rectangle");
    for (int k = 0; k < 2; ++k) dom_lo[k] = domain(0, k), dom_hi[k] = domain(1, k);
    for (size_t i = 0; i < input.size(); ++i) {
        const Eigen::MatrixXd& L = input[i];
        const std::string name = loop_name(int(i));
        require(L.cols() == 2, "trim: " + name + " must be a (k, 2) array of (u, v) vertices");
        require(L.allFinite(), "trim: " + name + " has NaN or infinite coordinates");
        std::vector<Point> pts;
        for (Eigen::Index r = 0; r < L.rows(); ++r) {
            Point p(L(r, 0), L(r, 1));
            if (pts.empty() || p != pts.back()) pts.push_back(p);
        }
        while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
        require(pts.size() >= 3, "trim: " + name + " has fewer than 3 distinct vertices");
        for (const Point& p : pts)
            require(p.x() >= dom_lo[0] - tol && p.x() <= dom_hi[0] + tol && p.y() >= dom_lo[1] - tol &&
                        p.y() <= dom_hi[1] + tol,
                    "trim: " + name + " leaves the parameter domain " + domain_text() + " at " + at(p));
        loops.push_back(std::move(pts));
    }
}

// Outer loop counter-clockwise, holes clockwise (the solid lies to the left).
void TrimRegion::Impl::orient() {
    const double scale = (dom_hi[0] - dom_lo[0]) * (dom_hi[1] - dom_lo[1]);
    area = 0.0;
    for (size_t i = 0; i < loops.size(); ++i) {
        double a = CGAL::polygon_area_2(loops[i].begin(), loops[i].end(), K());
        require(std::abs(a) > 1e-14 * scale, "trim: " + loop_name(int(i)) + " encloses no area");
        if ((a > 0) != (i == 0)) std::reverse(loops[i].begin(), loops[i].end());
        area += i == 0 ? std::abs(a) : -std::abs(a);
    }
    make_segments();
}

void TrimRegion::Impl::make_segments() {
    segs.clear();
    for (size_t i = 0; i < loops.size(); ++i) {
        const auto& L = loops[i];
        const int first = int(segs.size()), n = int(L.size());
        for (int j = 0; j < n; ++j) {
            Seg s;
            s.a = L[size_t(j)];
            s.b = L[size_t((j + 1) % n)];
            s.loop = int(i);
            s.index = j;
            s.prev = first + (j + n - 1) % n;
            segs.push_back(s);
        }
    }
}

// Every pair of segments whose boxes meet: neighbours in a loop may share
// only their common vertex, any other pair nothing at all.
void TrimRegion::Impl::check_crossings() const {
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, size_t>;
    std::vector<Box> boxes;
    boxes.reserve(segs.size());
    for (size_t i = 0; i < segs.size(); ++i) boxes.emplace_back((segs[i].a.bbox() + segs[i].b.bbox()), i);
    std::string problem;
    std::pair<size_t, size_t> first{segs.size(), segs.size()};
    auto report = [&](size_t i, size_t j, const std::string& what) {
        if (std::make_pair(i, j) < first) first = {i, j}, problem = what;
    };
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
        size_t i = std::min(x.info(), y.info()), j = std::max(x.info(), y.info());
        const Seg& s = segs[i];
        const Seg& t = segs[j];
        const size_t n = loops[size_t(s.loop)].size();
        if (s.loop == t.loop) {
            const bool next = size_t(t.index) == (size_t(s.index) + 1) % n;
            const bool prev = size_t(s.index) == (size_t(t.index) + 1) % n;
            if (next || prev) {
                // Shared vertex q; they overlap iff the far ends fold back along one line.
                const Seg& first_seg = next ? s : t;
                const Seg& second_seg = next ? t : s;
                const Point& p = first_seg.a;
                const Point& q = first_seg.b;
                const Point& r = second_seg.b;
                if (CGAL::orientation(p, q, r) == CGAL::COLLINEAR &&
                    (r.x() - q.x()) * (p.x() - q.x()) + (r.y() - q.y()) * (p.y() - q.y()) > 0)
                    report(i, j, "trim: " + loop_name(s.loop) + " folds back on itself at " + at(q));
                if (!(next && prev)) return;
            }
        }
        if (!CGAL::do_intersect(Segment(s.a, s.b), Segment(t.a, t.b))) return;
        Point where = s.a;
        auto res = CGAL::intersection(Segment(s.a, s.b), Segment(t.a, t.b));
        if (res) {
            if (const Point* p = boost::get<Point>(&*res)) where = *p;
            else if (const Segment* g = boost::get<Segment>(&*res)) where = g->source();
        }
        if (s.loop == t.loop)
            report(i, j, "trim: " + loop_name(s.loop) + " crosses or touches itself near " + at(where));
        else
            report(i, j, "trim: " + loop_name(s.loop) + " and " + loop_name(t.loop) + " cross or touch near " +
                             at(where));
    });
    require(problem.empty(), problem);
}

// Loops do not meet, so one vertex tells on which side of another loop a loop lies.
void TrimRegion::Impl::check_nesting() const {
    const auto& outer = loops[0];
    for (size_t h = 1; h < loops.size(); ++h) {
        require(CGAL::bounded_side_2(outer.begin(), outer.end(), loops[h][0], K()) == CGAL::ON_BOUNDED_SIDE,
                "trim: " + loop_name(int(h)) + " lies outside the outer loop (holes must lie inside it)");
        for (size_t g = 1; g < loops.size(); ++g)
            require(g == h || CGAL::bounded_side_2(loops[g].begin(), loops[g].end(), loops[h][0], K()) !=
                                  CGAL::ON_BOUNDED_SIDE,
                    "trim: " + loop_name(int(h)) + " lies inside " + loop_name(int(g)) +
                        "; nested holes are not supported (trim the island as a patch of its own)");
    }
}

int TrimRegion::Impl::full_side(const Point& q) const {
    bool inside = false;
    for (size_t i = 0; i < loops.size(); ++i) {
        const CGAL::Bounded_side b = CGAL::bounded_side_2(loops[i].begin(), loops[i].end(), q, K());
        if (b == CGAL::ON_BOUNDARY) return 0;
        if (i == 0) {
            if (b != CGAL::ON_BOUNDED_SIDE) return -1;
            inside = true;
        } else if (b == CGAL::ON_BOUNDED_SIDE) {
            return -1;
        }
    }
    return inside ? 1 : -1;
}

int TrimRegion::Impl::cell_index(int k, double x) const {
    int i = int(std::floor((x - g0[k]) / gh[k]));
    i = std::min(gn[k] - 1, std::max(0, i));
    while (i > 0 && x < cell_lo(k, i)) --i;
    while (i + 1 < gn[k] && x > cell_hi(k, i)) ++i;
    return i;
}

void TrimRegion::Impl::build_grid() {
    double lo[2] = {dom_lo[0], dom_lo[1]}, hi[2] = {dom_hi[0], dom_hi[1]};
    for (const auto& L : loops)
        for (const Point& p : L) {
            lo[0] = std::min(lo[0], p.x()), hi[0] = std::max(hi[0], p.x());
            lo[1] = std::min(lo[1], p.y()), hi[1] = std::max(hi[1], p.y());
        }
    const int n = std::min(512, std::max(1, int(std::ceil(std::sqrt(double(segs.size()))))));
    for (int k = 0; k < 2; ++k) {
        const double margin = 1e-9 * (hi[k] - lo[k]);  // every vertex strictly inside the grid
        gn[k] = n;
        g0[k] = lo[k] - margin;
        gh[k] = (hi[k] - lo[k] + 2 * margin) / n;
    }
    cell_segs.assign(size_t(gn[0] * gn[1]), {});
    for (size_t s = 0; s < segs.size(); ++s) {
        const Segment seg(segs[s].a, segs[s].b);
        const CGAL::Bbox_2 b = seg.bbox();
        const int i0 = cell_index(0, b.xmin()), i1 = cell_index(0, b.xmax());
        const int j0 = cell_index(1, b.ymin()), j1 = cell_index(1, b.ymax());
        for (int i = std::max(0, i0 - 1); i <= std::min(gn[0] - 1, i1 + 1); ++i)
            for (int j = std::max(0, j0 - 1); j <= std::min(gn[1] - 1, j1 + 1); ++j) {
                const Rect cell(Point(cell_lo(0, i), cell_lo(1, j)), Point(cell_hi(0, i), cell_hi(1, j)));
                if (CGAL::do_intersect(cell, seg)) cell_segs[size_t(i * gn[1] + j)].push_back(int(s));
            }
    }
    // Centre sides: walk from the neighbour's centre (the path lies in the two cells).
    center_side.assign(cell_segs.size(), 0);
    for (int i = 0; i < gn[0]; ++i)
        for (int j = 0; j < gn[1]; ++j) {
            const Point c = center(i, j);
            int s = 2;
            const int pi = j > 0 ? i : i - 1, pj = j > 0 ? j - 1 : j;
            if (pi >= 0) {
                const int prev = center_side[size_t(pi * gn[1] + pj)];
                if (prev != 0) {
                    std::vector<int> ids = cell_segs[size_t(pi * gn[1] + pj)];
                    const auto& mine = cell_segs[size_t(i * gn[1] + j)];
                    ids.insert(ids.end(), mine.begin(), mine.end());
                    std::sort(ids.begin(), ids.end());
                    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
                    s = walk(center(pi, pj), prev, c, segs, ids);
                }
            }
            if (s == 2) s = full_side(c);
            center_side[size_t(i * gn[1] + j)] = static_cast<signed char>(s);
        }
}

int TrimRegion::Impl::side(const Point& q) const {
    const double x[2] = {q.x(), q.y()};
    for (int k = 0; k < 2; ++k)
        if (x[k] < g0[k] || x[k] > g0[k] + gn[k] * gh[k]) return -1;  // beyond every loop
    const int i = cell_index(0, x[0]), j = cell_index(1, x[1]);
    const size_t c = size_t(i * gn[1] + j);
    if (center_side[c] == 0) return full_side(q);
    const int s = walk(center(i, j), center_side[c], q, segs, cell_segs[c]);
    return s == 2 ? full_side(q) : s;
}

std::vector<int> TrimRegion::Impl::candidates(const double lo[2], const double hi[2]) const {
    std::vector<int> ids;
    if (hi[0] < g0[0] || lo[0] > g0[0] + gn[0] * gh[0] || hi[1] < g0[1] || lo[1] > g0[1] + gn[1] * gh[1])
        return ids;
    const int i0 = cell_index(0, lo[0]), i1 = cell_index(0, hi[0]);
    const int j0 = cell_index(1, lo[1]), j1 = cell_index(1, hi[1]);
    for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) {
            const auto& cs = cell_segs[size_t(i * gn[1] + j)];
            ids.insert(ids.end(), cs.begin(), cs.end());
        }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

void TrimRegion::Impl::build(const std::vector<Eigen::MatrixXd>& input, const Eigen::Matrix2d& domain, double tol) {
    read_loops(input, domain, tol);
    make_segments();
    check_crossings();  // before orient(): a loop crossing itself may have no net area
    orient();
    check_nesting();
    build_grid();
}

TrimRegion::TrimRegion(const std::vector<Eigen::MatrixXd>& loops, const Eigen::Matrix2d& domain, double tol)
    : impl_(std::make_unique<Impl>()) {
    impl_->build(loops, domain, tol);
}
TrimRegion::~TrimRegion() = default;
TrimRegion::TrimRegion(TrimRegion&&) noexcept = default;
TrimRegion& TrimRegion::operator=(TrimRegion&&) noexcept = default;

int TrimRegion::loop_count() const { return int(impl_->loops.size()); }

Eigen::MatrixXd TrimRegion::loop(int i) const {
    require(i >= 0 && i < loop_count(), "trim: loop index out of range");
    const auto& L = impl_->loops[size_t(i)];
    Eigen::MatrixXd out(Eigen::Index(L.size()), 2);
    for (size_t r = 0; r < L.size(); ++r) out(Eigen::Index(r), 0) = L[r].x(), out(Eigen::Index(r), 1) = L[r].y();
    return out;
}

double TrimRegion::area() const { return impl_->area; }

Eigen::Matrix2d TrimRegion::domain() const {
    Eigen::Matrix2d d;
    d << impl_->dom_lo[0], impl_->dom_lo[1], impl_->dom_hi[0], impl_->dom_hi[1];
    return d;
}

int TrimRegion::side(double u, double v) const {
    require(std::isfinite(u) && std::isfinite(v), "trim: point coordinates must be finite");
    return impl_->side(Point(u, v));
}

Eigen::VectorXi TrimRegion::sides(const Eigen::MatrixXd& points) const {
    require(points.cols() == 2, "trim: points must be a (k, 2) array");
    require(points.allFinite(), "trim: points must be finite");
    Eigen::VectorXi out(points.rows());
    for (Eigen::Index r = 0; r < points.rows(); ++r) out[r] = impl_->side(Point(points(r, 0), points(r, 1)));
    return out;
}

bool TrimRegion::cuts(const double lo[2], const double hi[2]) const {
    for (int id : impl_->candidates(lo, hi))
        if (enters(impl_->segs[size_t(id)], lo, hi)) return true;
    return false;
}

// ---------------------------------------------------------------- rules

namespace internal {

class RuleBuilder {
public:
    RuleBuilder(const TrimRegion::Impl& region, const TrimRuleOptions& opt) : R_(region), opt_(opt) {
        for (int k = 0; k < 2; ++k) {
            require(opt.nq[k] >= 1 && opt.nq[k] <= 64, "trim: Gauss points per direction must be 1..64");
            g_[k] = &gauss_legendre(opt.nq[k]);
        }
        require(opt.depth >= 0 && opt.depth <= 20, "trim: the subdivision depth must be 0..20");
        require(opt.extra_depth >= 0 && opt.extra_depth <= 20, "trim: the extra depth must be 0..20");
        require(opt.triangle_degree >= 0 && opt.triangle_degree <= 60, "trim: the triangle degree must be 0..60");
        // Collapsed (Duffy) rule: exact for total degree d with the extra factor s of the map.
        ts_ = &gauss_legendre((opt.triangle_degree + 3) / 2);
        tt_ = &gauss_legendre((opt.triangle_degree + 2) / 2);
    }

    TrimRule run(const double lo[2], const double hi[2]) {
        TrimRule rule;
        std::vector<int> cand = R_.candidates(lo, hi);
        std::vector<int> cut = cutting(cand, lo, hi);
        if (cut.empty()) {
            rule.status = R_.side(Point(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]))) > 0 ? 1 : -1;
            if (rule.status > 0) gauss(lo, hi);
        } else {
            rule.status = 0;
            recurse(lo, hi, cut, 0);
        }
        const Eigen::Index n = Eigen::Index(w_.size());
        rule.points.resize(n, 2);
        rule.weights.resize(n);
        for (Eigen::Index i = 0; i < n; ++i) {
            rule.points(i, 0) = x_[size_t(2 * i)];
            rule.points(i, 1) = x_[size_t(2 * i + 1)];
            rule.weights[i] = w_[size_t(i)];
        }
        rule.cells = cells_;
        rule.slices = slices_;
        rule.triangles = triangles_;
        return rule;
    }

private:
    std::vector<int> cutting(const std::vector<int>& cand, const double lo[2], const double hi[2]) const {
        std::vector<int> out;
        for (int id : cand)
            if (enters(R_.segs[size_t(id)], lo, hi)) out.push_back(id);
        return out;
    }

    // Cut cells are split 2 x 2 until `depth`; uncut ones lie on one side.
    void recurse(const double lo[2], const double hi[2], const std::vector<int>& cut, int level) {
        if (level >= opt_.depth) {
            if (opt_.leaf == LeafRule::Points) return sampled(lo, hi);
            if (opt_.leaf == LeafRule::Triangles) return clipped(lo, hi, cut);
            if (slices(lo, hi, cut)) return;
            if (level >= opt_.depth + opt_.extra_depth) return clipped(lo, hi, cut);
        }
        const double mid[2] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])};
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) {
                const double clo[2] = {a ? mid[0] : lo[0], b ? mid[1] : lo[1]};
                const double chi[2] = {a ? hi[0] : mid[0], b ? hi[1] : mid[1]};
                std::vector<int> sub = cutting(cut, clo, chi);
                if (!sub.empty()) {
                    recurse(clo, chi, sub, level + 1);
                } else if (R_.side(Point(0.5 * (clo[0] + chi[0]), 0.5 * (clo[1] + chi[1]))) > 0) {
                    gauss(clo, chi);
                }
            }
    }

    struct Piece {
        double a[2], b[2];
    };

    // Slices of the cell along lines x_k = const (k the outer parameter):
    // Gauss points in x_k, and on each line Gauss points in every inside
    // interval between the line's crossings with the loops. Exact up to the
    // loops' polygonal approximation when the inside length of the lines is
    // smooth in x_k: x_k is split where a loop crosses the cell's sides,
    // turns back in x_k, has a corner, or runs along a line. False (nothing
    // added) if curved loops run steeply against both parameters: the caller
    // subdivides.
    bool slices(const double lo[2], const double hi[2], const std::vector<int>& cut) {
        std::vector<Piece> pieces;
        std::vector<double> breaks[2];
        int turning[2] = {0, 0};
        double steep[2] = {0.0, 0.0};  // largest |dx_i / dx_k| of the curved parts
        for (int id : cut) {
            const Seg& s = R_.segs[size_t(id)];
            Point p0, p1;
            double t0, t1;
            if (!piece(s, lo, hi, p0, p1, t0, t1)) continue;
            pieces.push_back({{p0.x(), p0.y()}, {p1.x(), p1.y()}});
            // Where a loop reaches the cell's sides the number of crossings changes.
            const bool inner0 = strictly_inside(p0, lo, hi), inner1 = strictly_inside(p1, lo, hi);
            for (int k = 0; k < 2; ++k) {
                if (!inner0) breaks[k].push_back(k ? p0.y() : p0.x());
                if (!inner1) breaks[k].push_back(k ? p1.y() : p1.x());
            }
            const double a[2] = {s.a.x(), s.a.y()}, b[2] = {s.b.x(), s.b.y()};
            for (int k = 0; k < 2; ++k)
                if (a[k] == b[k]) breaks[k].push_back(a[k]);
            if (t0 != 0.0 || !inner0) continue;
            // s.a is a vertex in the cell. A corner only needs a break; where
            // a smoothly curved loop runs steeply against x_k, or turns back,
            // the inside length of the lines is (nearly) singular in x_k.
            const Seg& p = R_.segs[size_t(s.prev)];
            const double din[2] = {a[0] - p.a.x(), a[1] - p.a.y()};
            const double dout[2] = {b[0] - a[0], b[1] - a[1]};
            const double turn = std::atan2(std::abs(din[0] * dout[1] - din[1] * dout[0]),
                                           din[0] * dout[0] + din[1] * dout[1]);
            for (int k = 0; k < 2; ++k) {
                if (turn > kCorner) {
                    breaks[k].push_back(a[k]);
                    continue;
                }
                if (din[k] * dout[k] <= 0.0) ++turning[k];
                for (const double* d : {din, dout})
                    steep[k] = std::max(steep[k], d[k] == 0.0 ? HUGE_VAL : std::abs(d[1 - k] / d[k]));
            }
        }
        int k = steep[0] <= steep[1] ? 0 : 1;
        if (turning[k] > 0 || steep[k] > kSteep) return false;
        const int i = 1 - k;
        std::vector<double>& br = breaks[k];
        br.push_back(lo[k]);
        br.push_back(hi[k]);
        std::sort(br.begin(), br.end());
        std::vector<double> ys;
        for (size_t m = 0; m + 1 < br.size(); ++m) {
            const double x0 = std::max(lo[k], br[m]), x1 = std::min(hi[k], br[m + 1]);
            if (!(x1 > x0)) continue;
            for (size_t q = 0; q < g_[k]->x.size(); ++q) {
                const double x = x0 + (x1 - x0) * g_[k]->x[q];
                const double wx = (x1 - x0) * g_[k]->w[q];
                ys.assign({lo[i], hi[i]});
                for (const Piece& pc : pieces) {
                    const double c0 = pc.a[k], c1 = pc.b[k];
                    if (c0 == c1 || x < std::min(c0, c1) || x >= std::max(c0, c1)) continue;
                    const double y = pc.a[i] + (x - c0) / (c1 - c0) * (pc.b[i] - pc.a[i]);
                    ys.push_back(std::min(hi[i], std::max(lo[i], y)));
                }
                std::sort(ys.begin(), ys.end());
                for (size_t j = 0; j + 1 < ys.size(); ++j) {
                    const double y0 = ys[j], y1 = ys[j + 1];
                    if (!(y1 > y0)) continue;
                    double mid[2];
                    mid[k] = x, mid[i] = 0.5 * (y0 + y1);
                    if (R_.side(Point(mid[0], mid[1])) <= 0) continue;
                    for (size_t r = 0; r < g_[i]->x.size(); ++r) {
                        double pt[2];
                        pt[k] = x, pt[i] = y0 + (y1 - y0) * g_[i]->x[r];
                        add(pt[0], pt[1], wx * (y1 - y0) * g_[i]->w[r]);
                    }
                }
            }
        }
        ++slices_;
        return true;
    }

    // Tensor Gauss rule of the box.
    void gauss(const double lo[2], const double hi[2]) {
        const double h[2] = {hi[0] - lo[0], hi[1] - lo[1]};
        for (size_t i = 0; i < g_[0]->x.size(); ++i)
            for (size_t j = 0; j < g_[1]->x.size(); ++j)
                add(lo[0] + h[0] * g_[0]->x[i], lo[1] + h[1] * g_[1]->x[j], h[0] * h[1] * g_[0]->w[i] * g_[1]->w[j]);
        ++cells_;
    }

    // §7.2: Gauss points that sample zero density contribute nothing; a
    // point on a loop counts half.
    void sampled(const double lo[2], const double hi[2]) {
        const double h[2] = {hi[0] - lo[0], hi[1] - lo[1]};
        for (size_t i = 0; i < g_[0]->x.size(); ++i)
            for (size_t j = 0; j < g_[1]->x.size(); ++j) {
                const double u = lo[0] + h[0] * g_[0]->x[i], v = lo[1] + h[1] * g_[1]->x[j];
                const int s = R_.side(Point(u, v));
                if (s >= 0) add(u, v, (s > 0 ? 1.0 : 0.5) * h[0] * h[1] * g_[0]->w[i] * g_[1]->w[j]);
            }
        ++cells_;
    }

    // The cell triangulated with the clipped loop segments as constraints:
    // every triangle lies wholly inside or outside the material.
    void clipped(const double lo[2], const double hi[2], const std::vector<int>& cut) {
        using Vb = CGAL::Triangulation_vertex_base_2<K>;
        using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
        using TDS = CGAL::Triangulation_data_structure_2<Vb, Fb>;
        using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, TDS, CGAL::Exact_predicates_tag>;
        CDT cdt;
        cdt.insert(Point(lo[0], lo[1]));
        cdt.insert(Point(hi[0], lo[1]));
        cdt.insert(Point(hi[0], hi[1]));
        cdt.insert(Point(lo[0], hi[1]));
        for (int id : cut) {
            Point p0, p1;
            double t0, t1;
            if (piece(R_.segs[size_t(id)], lo, hi, p0, p1, t0, t1)) cdt.insert_constraint(p0, p1);
        }
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
            const Point& A = f->vertex(0)->point();
            const Point& B = f->vertex(1)->point();
            const Point& C = f->vertex(2)->point();
            const Point g((A.x() + B.x() + C.x()) / 3.0, (A.y() + B.y() + C.y()) / 3.0);
            if (R_.side(g) > 0) triangle(A, B, C);
        }
    }

    // Collapsed Gauss rule: x = A + s((B - A) + t(C - B)), dx = 2|T| s ds dt.
    void triangle(const Point& A, const Point& B, const Point& C) {
        const double area2 = std::abs((B.x() - A.x()) * (C.y() - A.y()) - (B.y() - A.y()) * (C.x() - A.x()));
        if (area2 == 0.0) return;
        for (size_t i = 0; i < ts_->x.size(); ++i)
            for (size_t j = 0; j < tt_->x.size(); ++j) {
                const double s = ts_->x[i], t = tt_->x[j];
                const double u = A.x() + s * ((B.x() - A.x()) + t * (C.x() - B.x()));
                const double v = A.y() + s * ((B.y() - A.y()) + t * (C.y() - B.y()));
                add(u, v, area2 * s * ts_->w[i] * tt_->w[j]);
            }
        ++triangles_;
    }

    void add(double u, double v, double w) {
        x_.push_back(u);
        x_.push_back(v);
        w_.push_back(w);
    }

    const TrimRegion::Impl& R_;
    const TrimRuleOptions& opt_;
    const GaussRule* g_[2] = {nullptr, nullptr};
    const GaussRule* ts_ = nullptr;
    const GaussRule* tt_ = nullptr;
    // Turning angle (radians) above which a polygon vertex is a corner of
    // the loop, not a step of its approximation of a smooth curve.
    static constexpr double kCorner = 0.1;
    // Largest slope of a curved loop against the outer parameter of slices.
    static constexpr double kSteep = 2.0;
    std::vector<double> x_, w_;
    int cells_ = 0, triangles_ = 0, slices_ = 0;
};

}  // namespace internal

TrimRule trim_rule(const TrimRegion& region, const double lo[2], const double hi[2], const TrimRuleOptions& opt) {
    require(std::isfinite(lo[0]) && std::isfinite(lo[1]) && std::isfinite(hi[0]) && std::isfinite(hi[1]) &&
                lo[0] < hi[0] && lo[1] < hi[1],
            "trim: an element box must have lo < hi in both parameters");
    RuleBuilder b(region.impl(), opt);
    return b.run(lo, hi);
}

std::vector<TrimRule> trim_rules(const TrimRegion& region, const Eigen::MatrixXd& boxes, const TrimRuleOptions& opt,
                                 int threads) {
    require(boxes.cols() == 4, "trim: boxes must be (n, 4): lo_u, lo_v, hi_u, hi_v");
    require(threads >= 1 && threads <= 256, "trim: threads must be 1..256");
    { RuleBuilder check(region.impl(), opt); }  // validate the options once, outside the parallel loop
    std::vector<TrimRule> out(size_t(boxes.rows()));
    std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (Eigen::Index e = 0; e < boxes.rows(); ++e) {
        try {
            const double lo[2] = {boxes(e, 0), boxes(e, 1)}, hi[2] = {boxes(e, 2), boxes(e, 3)};
            out[size_t(e)] = trim_rule(region, lo, hi, opt);
        } catch (...) {
#pragma omp critical(dnurbs_trim_error)
            if (!error) error = std::current_exception();
        }
    }
    if (error) std::rethrow_exception(error);
    return out;
}

}  // namespace dnurbs
