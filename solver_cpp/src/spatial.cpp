// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/spatial.hpp"

#include <CGAL/Euclidean_distance.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

// A kd-tree item: coordinates and the index of the point it came from.
struct Sample {
    double xyz[3];
    int index;
};

struct SampleCoordinates {
    using result_type = const double*;
    const double* operator()(const Sample& s) const { return s.xyz; }
    const double* operator()(const Sample& s, int) const { return s.xyz + 3; }  // past-the-end
};

using Traits = CGAL::Search_traits<double, Sample, const double*, SampleCoordinates, CGAL::Dimension_tag<3>>;
using Search = CGAL::Orthogonal_k_neighbor_search<Traits, CGAL::Euclidean_distance<Traits>>;
using Tree = Search::Tree;

// Runs body(i) for i in [0, n) on `threads` threads; the first exception
// thrown by any iteration is rethrown after the loop (none may leave an
// OpenMP region).
template <class Body>
void parallel_for(int n, int threads, Body body) {
    std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 64) num_threads(std::max(threads, 1))
    for (int i = 0; i < n; ++i) {
        try {
            body(i);
        } catch (...) {
#pragma omp critical(dnurbs_spatial_error)
            if (!error) error = std::current_exception();
        }
    }
    if (error) std::rethrow_exception(error);
}

struct Domain {
    double lo[2], hi[2];
    bool periodic[2];
    explicit Domain(const Model& m) {
        for (int d = 0; d < 2; ++d) {
            lo[d] = m.basis(d).domain_start();
            hi[d] = m.basis(d).domain_end();
            periodic[d] = m.basis(d).periodic();
        }
    }
    double clamp(int d, double u) const { return periodic[d] ? u : std::min(hi[d], std::max(lo[d], u)); }
    bool at_lower(int d, double u) const { return !periodic[d] && u <= lo[d]; }
    bool at_upper(int d, double u) const { return !periodic[d] && u >= hi[d]; }
};

// Rational surface point and its parametric derivatives up to order 2 (the
// quotient rule on the homogeneous form A / W), without the weight columns
// of the Jacobian and without allocation: the hot loop of the projection.
class SurfaceEvaluator {
public:
    explicit SurfaceEvaluator(const Model& m) : m_(m), p_(m.p().data()), nv_(m.count(1)) {
        for (int d = 0; d < 2; ++d) deg_[d] = m.basis(d).degree();
    }

    // Rows of d: s, s_u, s_v, s_uu, s_uv, s_vv (terms up to `order`).
    void point(const double uv[2], int order, Eigen::Vector3d d[6]) {
        basis(uv, order);
        double A[6][3] = {{0}}, W[6] = {0};
        const int nt = order == 0 ? 1 : order == 1 ? 3 : 6;
        static const int du[6] = {0, 1, 0, 2, 1, 0}, dv[6] = {0, 0, 1, 0, 1, 2};
        for (int a = 0; a <= deg_[0]; ++a)
            for (int b = 0; b <= deg_[1]; ++b) {
                const double* P = p_ + 4 * (pole_[0][a] * nv_ + pole_[1][b]);
                for (int k = 0; k < nt; ++k) {
                    const double B = P[3] * N_[0](du[k], a) * N_[1](dv[k], b);
                    W[k] += B;
                    for (int x = 0; x < 3; ++x) A[k][x] += B * P[x];
                }
            }
        Eigen::Vector3d Av[6];
        for (int k = 0; k < nt; ++k) Av[k] = Eigen::Vector3d(A[k][0], A[k][1], A[k][2]);
        const double iW = 1.0 / W[0];
        d[0] = Av[0] * iW;
        if (order < 1) return;
        d[1] = (Av[1] - W[1] * d[0]) * iW;
        d[2] = (Av[2] - W[2] * d[0]) * iW;
        if (order < 2) return;
        d[3] = (Av[3] - 2 * W[1] * d[1] - W[3] * d[0]) * iW;
        d[4] = (Av[4] - W[1] * d[2] - W[2] * d[1] - W[4] * d[0]) * iW;
        d[5] = (Av[5] - 2 * W[2] * d[2] - W[5] * d[0]) * iW;
    }

    // Control points and rational basis values R_i = w_i B_i / W (frozen
    // weights: the collocation row) at uv; returns their number.
    int collocation(const double uv[2], int* cp, double* R) {
        basis(uv, 0);
        int l = 0;
        double W = 0;
        for (int a = 0; a <= deg_[0]; ++a)
            for (int b = 0; b <= deg_[1]; ++b, ++l) {
                cp[l] = pole_[0][a] * nv_ + pole_[1][b];
                R[l] = p_[4 * cp[l] + 3] * N_[0](0, a) * N_[1](0, b);
                W += R[l];
            }
        for (int i = 0; i < l; ++i) R[i] /= W;
        return l;
    }

private:
    void basis(const double uv[2], int order) {
        // The projection ends with the collocation row at the parameters it
        // has just evaluated: the basis values there are already at hand.
        if (order <= cached_order_ && uv[0] == cached_uv_[0] && uv[1] == cached_uv_[1]) return;
        cached_order_ = order;
        cached_uv_[0] = uv[0];
        cached_uv_[1] = uv[1];
        for (int d = 0; d < 2; ++d) {
            const KnotVector& kv = m_.basis(d);
            const double u = kv.wrap(uv[d]);
            const int s = kv.find_span(u), p = deg_[d], nd = std::min(order, p);
            kv.evaluate(s, u, nd, N_[d].topLeftCorner(nd + 1, p + 1));
            for (int k = nd + 1; k <= order; ++k) N_[d].row(k).setZero();
            for (int r = 0; r <= p; ++r) pole_[d][r] = kv.pole_of(s - p + r);
        }
    }

    const Model& m_;
    const double* p_;
    int nv_;
    int deg_[2];
    Eigen::Matrix<double, 3, KnotVector::kMaxDegree + 1> N_[2];
    int cached_order_ = -1;  // N_ and pole_ hold the basis at cached_uv_ up to this order
    double cached_uv_[2] = {0.0, 0.0};
    int pole_[2][KnotVector::kMaxDegree + 1];
};

// Squared distance ½|s - x|² and its parametric gradient, Hessian and
// Gauss-Newton matrix at (u, v).
struct Objective {
    double f = 0, g[2] = {0, 0}, H[2][2] = {{0, 0}, {0, 0}}, G[2][2] = {{0, 0}, {0, 0}};
    Eigen::Vector3d s, su, sv;
    void at(SurfaceEvaluator& ev, const double uv[2], const Eigen::Vector3d& x) {
        Eigen::Vector3d d[6];
        ev.point(uv, 2, d);
        s = d[0];
        su = d[1];
        sv = d[2];
        const Eigen::Vector3d r = d[0] - x;
        f = 0.5 * r.squaredNorm();
        g[0] = d[1].dot(r);
        g[1] = d[2].dot(r);
        G[0][0] = d[1].dot(d[1]);  // first fundamental form
        G[0][1] = G[1][0] = d[1].dot(d[2]);
        G[1][1] = d[2].dot(d[2]);
        H[0][0] = G[0][0] + d[3].dot(r);
        H[0][1] = H[1][0] = G[0][1] + d[4].dot(r);
        H[1][1] = G[1][1] + d[5].dot(r);
    }
};

// Solves A δ = -g over the free parameters; false if A is not positive
// definite there.
bool newton_direction(const double A[2][2], const double g[2], const bool free[2], double delta[2]) {
    delta[0] = delta[1] = 0.0;
    if (free[0] && free[1]) {
        const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
        if (!(A[0][0] > 0) || !(det > 1e-14 * A[0][0] * A[1][1])) return false;
        delta[0] = (-g[0] * A[1][1] + g[1] * A[0][1]) / det;
        delta[1] = (-g[1] * A[0][0] + g[0] * A[1][0]) / det;
        return true;
    }
    for (int d = 0; d < 2; ++d)
        if (free[d]) {
            if (!(A[d][d] > 0)) return false;
            delta[d] = -g[d] / A[d][d];
        }
    return true;
}

// Bounded Newton iteration on ½|s(u, v) - x|² from uv; uv is updated and ob
// holds the objective there. Returns the iterations used (-1: not converged).
int newton_project(SurfaceEvaluator& ev, const Domain& dom, const Eigen::Vector3d& x, double uv[2], int max_it,
                   double tol, Objective& ob) {
    const double range[2] = {dom.hi[0] - dom.lo[0], dom.hi[1] - dom.lo[1]};
    ob.at(ev, uv, x);
    for (int it = 0; it < max_it; ++it) {
        // A parameter on its bound stays there while the gradient pushes outward.
        bool free[2];
        for (int d = 0; d < 2; ++d)
            free[d] = !((dom.at_lower(d, uv[d]) && ob.g[d] > 0) || (dom.at_upper(d, uv[d]) && ob.g[d] < 0));
        if (!free[0] && !free[1]) return it;
        double delta[2];
        if (!newton_direction(ob.H, ob.g, free, delta)) {
            // Far from the surface the Hessian may be indefinite: Gauss-Newton
            // with a small Levenberg shift always descends.
            double A[2][2] = {{ob.G[0][0], ob.G[0][1]}, {ob.G[1][0], ob.G[1][1]}};
            const double shift = 1e-10 * (A[0][0] + A[1][1]) + 1e-300;
            A[0][0] += shift;
            A[1][1] += shift;
            if (!newton_direction(A, ob.g, free, delta)) return it;
        }
        // A step below the tolerance changes nothing worth an evaluation.
        double full = 0.0;
        for (int d = 0; d < 2; ++d) full = std::max(full, std::abs(dom.clamp(d, uv[d] + delta[d]) - uv[d]) / range[d]);
        if (full < tol) return it + 1;
        // Backtracking on the clamped step.
        double step = 1.0, moved = 0.0;
        bool accepted = false;
        for (int ls = 0; ls < 40 && !accepted; ++ls, step *= 0.5) {
            double cand[2];
            moved = 0.0;
            for (int d = 0; d < 2; ++d) {
                cand[d] = dom.clamp(d, uv[d] + step * delta[d]);
                moved = std::max(moved, std::abs(cand[d] - uv[d]) / range[d]);
            }
            if (moved == 0.0) break;
            Objective ot;
            ot.at(ev, cand, x);
            if (ot.f <= ob.f) {
                uv[0] = cand[0];
                uv[1] = cand[1];
                ob = ot;
                accepted = true;
            }
        }
        if (!accepted || moved < tol) return it + 1;
    }
    return -1;
}

int default_samples(const Model& m, int d, int requested) {
    if (requested > 0) return std::max(requested, 2);
    const int spans = int(m.basis(d).spans().size());
    return std::min(301, std::max(17, 6 * spans + 1));
}

}  // namespace

struct PointTree::Impl {
    Tree tree;
};

PointTree::PointTree(const RowMatrix3& points) : impl_(std::make_unique<Impl>()) {
    require(points.rows() >= 1, "kd-tree: no points");
    require(points.allFinite(), "kd-tree: points must be finite");
    std::vector<Sample> items(size_t(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
        for (int x = 0; x < 3; ++x) items[size_t(i)].xyz[x] = points(i, x);
        items[size_t(i)].index = int(i);
    }
    impl_->tree.insert(items.begin(), items.end());
    impl_->tree.build();  // explicitly, so that queries may run in parallel
}

PointTree::~PointTree() = default;

int PointTree::size() const { return int(impl_->tree.size()); }

void PointTree::nearest(const RowMatrix3& queries, Eigen::VectorXi& index, Eigen::VectorXd& dist2, int threads) const {
    require(queries.allFinite(), "kd-tree: query points must be finite");
    const int n = int(queries.rows());
    index.resize(n);
    dist2.resize(n);
    const Tree& tree = impl_->tree;
    parallel_for(n, threads, [&](int i) {
        Sample q{{queries(i, 0), queries(i, 1), queries(i, 2)}, -1};
        Search search(tree, q, 1);
        const auto& hit = *search.begin();
        index[i] = hit.first.index;
        dist2[i] = hit.second;  // the Euclidean transformed distance is squared
    });
}

void sample_surface(const Model& m, int nu, int nv, RowMatrix2& params, RowMatrix3& points) {
    require(m.dim() == 2, "sample_surface: the model is not a surface");
    require(nu >= 2 && nv >= 2, "sample_surface: at least 2 samples per direction");
    const Domain dom(m);
    params.resize(Eigen::Index(nu) * nv, 2);
    points.resize(Eigen::Index(nu) * nv, 3);
    SurfaceEvaluator ev(m);
    Eigen::Vector3d d[6];
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            // Periodic directions: the closing sample would repeat the first.
            const double a = dom.periodic[0] ? double(i) / nu : double(i) / (nu - 1);
            const double b = dom.periodic[1] ? double(j) / nv : double(j) / (nv - 1);
            const double uv[2] = {dom.lo[0] + a * (dom.hi[0] - dom.lo[0]), dom.lo[1] + b * (dom.hi[1] - dom.lo[1])};
            ev.point(uv, 0, d);
            const Eigen::Index k = Eigen::Index(i) * nv + j;
            params.row(k) << uv[0], uv[1];
            points.row(k) = d[0].transpose();
        }
}

SurfaceProjection project_points(const Model& m, const RowMatrix3& points, const RowMatrix2& start,
                                 const ProjectionSettings& settings) {
    require(m.dim() == 2, "projection: the model is not a surface");
    require(start.rows() == points.rows(), "projection: one start per point expected");
    require(points.allFinite(), "projection: points must be finite");
    require(start.allFinite(), "projection: start parameters must be finite");
    require(settings.max_iterations >= 0, "projection: max_iterations must be >= 0");
    const Domain dom(m);
    const int n = int(points.rows());
    SurfaceProjection out;
    out.params.resize(n, 2);
    out.foot.resize(n, 3);
    out.distance.resize(n);
    out.du.resize(n, 3);
    out.dv.resize(n, 3);
    out.bound.resize(n);
    const int nl = m.nloc();
    out.cp.resize(n, nl);
    out.R.resize(n, nl);
    out.iterations.resize(n);
    const int T = std::max(settings.threads, 1);
    parallel_for(n, T, [&](int i) {
        SurfaceEvaluator ev(m);
        const Eigen::Vector3d x = points.row(i).transpose();
        double uv[2] = {dom.clamp(0, start(i, 0)), dom.clamp(1, start(i, 1))};
        Objective ob;
        const int its = newton_project(ev, dom, x, uv, settings.max_iterations, settings.tolerance, ob);
        out.params.row(i) << uv[0], uv[1];
        out.foot.row(i) = ob.s.transpose();
        out.distance[i] = (ob.s - x).norm();
        out.du.row(i) = ob.su.transpose();
        out.dv.row(i) = ob.sv.transpose();
        out.bound[i] = (dom.at_lower(0, uv[0]) || dom.at_upper(0, uv[0]) ? 1 : 0) |
                       (dom.at_lower(1, uv[1]) || dom.at_upper(1, uv[1]) ? 2 : 0);
        int cpl[(KnotVector::kMaxDegree + 1) * (KnotVector::kMaxDegree + 1)];
        double Rl[(KnotVector::kMaxDegree + 1) * (KnotVector::kMaxDegree + 1)];
        ev.collocation(uv, cpl, Rl);
        for (int k = 0; k < nl; ++k) {
            out.cp(i, k) = cpl[k];
            out.R(i, k) = Rl[k];
        }
        out.iterations[i] = its < 0 ? settings.max_iterations : its;
        if (its < 0 && settings.max_iterations > 0) {
#pragma omp atomic
            ++out.not_converged;
        }
    });
    return out;
}

SurfaceProjection closest_points(const Model& m, const RowMatrix3& points, const RowMatrix2* previous,
                                 const ProjectionSettings& settings) {
    require(m.dim() == 2, "closest points: the model is not a surface");
    require(!previous || previous->rows() == points.rows(), "closest points: one previous parameter pair per point");
    RowMatrix2 sp;
    RowMatrix3 sx;
    sample_surface(m, default_samples(m, 0, settings.samples[0]), default_samples(m, 1, settings.samples[1]), sp, sx);
    const PointTree tree(sx);
    Eigen::VectorXi nearest;
    Eigen::VectorXd d2;
    tree.nearest(points, nearest, d2, settings.threads);
    RowMatrix2 start(points.rows(), 2);
    for (Eigen::Index i = 0; i < points.rows(); ++i) start.row(i) = sp.row(nearest[i]);
    if (previous) {
        // Keep last round's correspondence where it is still the better start.
        const Domain dom(m);
        const int T = std::max(settings.threads, 1);
        parallel_for(int(points.rows()), T, [&](int i) {
            const double uv[2] = {dom.clamp(0, (*previous)(i, 0)), dom.clamp(1, (*previous)(i, 1))};
            SurfaceEvaluator ev(m);
            Eigen::Vector3d d[6];
            ev.point(uv, 0, d);
            if ((d[0].transpose() - points.row(i)).squaredNorm() < d2[i]) start.row(i) << uv[0], uv[1];
        });
    }
    return project_points(m, points, start, settings);
}

void surface_points(const Model& m, const RowMatrix2& params, RowMatrix3& points, RowMatrixXi& cp,
                    RowMatrixXd& R) {
    require(m.dim() == 2, "surface points: the model is not a surface");
    require(params.allFinite(), "surface points: parameters must be finite");
    const Domain dom(m);
    const int n = int(params.rows()), nl = m.nloc();
    points.resize(n, 3);
    cp.resize(n, nl);
    R.resize(n, nl);
    SurfaceEvaluator ev(m);
    Eigen::Vector3d pt[6];
    int cpl[(KnotVector::kMaxDegree + 1) * (KnotVector::kMaxDegree + 1)];
    double Rl[(KnotVector::kMaxDegree + 1) * (KnotVector::kMaxDegree + 1)];
    for (int i = 0; i < n; ++i) {
        for (int d = 0; d < 2; ++d) {
            const double u = params(i, d);
            const double tol = 1e-12 * (dom.hi[d] - dom.lo[d]);
            require(dom.periodic[d] || (u >= dom.lo[d] - tol && u <= dom.hi[d] + tol),
                    "surface points: parameter " + std::to_string(u) + " of point " + std::to_string(i) +
                        " lies outside the domain");
        }
        const double uv[2] = {params(i, 0), params(i, 1)};
        ev.point(uv, 0, pt);
        points.row(i) = pt[0].transpose();
        ev.collocation(uv, cpl, Rl);
        for (int k = 0; k < nl; ++k) {
            cp(i, k) = cpl[k];
            R(i, k) = Rl[k];
        }
    }
}


namespace {

// Q's six distinct entries (x <= z), in the order of kPairX/kPairZ.
constexpr int kPairX[6] = {0, 0, 0, 1, 1, 2};
constexpr int kPairZ[6] = {0, 1, 2, 1, 2, 2};

// Running sums of one cell: for each pair of local control points a <= b
// the six weighted products Σ R_a R_b Q_xz (stored [a][b][k], k the pair of
// coordinates, so that a point's update is one contiguous sweep), and the
// right-hand side Σ R_a Qy_x (nloc x 3).
struct CellAccumulator {
    std::vector<double> gram, rhs;
    explicit CellAccumulator(int nloc) : gram(size_t(6) * nloc * nloc, 0.0), rhs(size_t(3) * nloc, 0.0) {}
};

// Adds one point. NLOC > 0 fixes the row length at compile time (the common
// nets) so that the sweeps unroll; 0 reads it from nloc. The sums do not
// alias the point's values (__restrict lets the compiler vectorize: 6x
// faster than the plain loop on a 20,000-point bicubic fit).
template <int NLOC>
void accumulate(CellAccumulator& acc, const double* __restrict R, int nloc, const double* __restrict q,
                const double* __restrict qy) {
    const int L = NLOC > 0 ? NLOC : nloc;
    double* __restrict g = acc.gram.data();
    double* __restrict r = acc.rhs.data();
    for (int a = 0; a < L; ++a) {
        const double ra = R[a];
        double* ga = g + size_t(6) * (size_t(a) * L + a);
        for (int b = a; b < L; ++b, ga += 6) {
            const double rab = ra * R[b];
            for (int k = 0; k < 6; ++k) ga[k] += rab * q[k];
        }
        for (int x = 0; x < 3; ++x) r[3 * a + x] += ra * qy[x];
    }
}

using Accumulate = void (*)(CellAccumulator&, const double*, int, const double*, const double*);

Accumulate accumulator_for(int nloc) {
    switch (nloc) {
        case 9: return accumulate<9>;    // biquadratic
        case 12: return accumulate<12>;  // quadratic x cubic
        case 16: return accumulate<16>;  // bicubic
        case 25: return accumulate<25>;  // biquartic
        default: return accumulate<0>;
    }
}

// The data points grouped by knot-span cell. A cell is named by the first
// control point of its points' collocation rows (any of its points names
// its control points). Cells in order of first appearance; the points of
// cell c are order[start[c] .. start[c + 1]).
struct CellGroups {
    std::vector<int> first_point, start, order;
};

CellGroups group_by_cell(const Eigen::Ref<const RowMatrixXi>& cp, int ncp) {
    const int n = int(cp.rows());
    std::vector<int> slot(static_cast<size_t>(ncp), -1), cell(static_cast<size_t>(n));
    CellGroups g;
    std::vector<int> count;
    for (int i = 0; i < n; ++i) {
        const int key = cp(i, 0);
        require(key >= 0 && key < ncp, "cell sums: control point index out of range");
        if (slot[size_t(key)] < 0) {
            slot[size_t(key)] = int(g.first_point.size());
            g.first_point.push_back(i);
            count.push_back(0);
        }
        cell[size_t(i)] = slot[size_t(key)];
        ++count[size_t(cell[size_t(i)])];
    }
    // Counting sort of the points by cell.
    g.start.assign(count.size() + 1, 0);
    for (size_t c = 0; c < count.size(); ++c) g.start[c + 1] = g.start[c] + count[c];
    std::vector<int> next(g.start.begin(), g.start.end() - 1);
    g.order.resize(size_t(n));
    for (int i = 0; i < n; ++i) g.order[size_t(next[size_t(cell[size_t(i)])]++)] = i;
    return g;
}

// A cell's sums as its (3 nloc)² block (row-major, unknowns 3 l + x) and 3 nloc right-hand side.
void write_cell(const CellAccumulator& acc, int nloc, double* block, double* rhs) {
    const int m = 3 * nloc;
    for (int p = 0; p < nloc; ++p)
        for (int q = p; q < nloc; ++q)
            for (int k = 0; k < 6; ++k) {
                const double g = acc.gram[size_t(6) * (size_t(p) * nloc + q) + k];
                const int x = kPairX[k], z = kPairZ[k];
                // Symmetric twice over: (p, x; q, z) = (q, z; p, x), and Q's x <-> z.
                block[size_t(3 * p + x) * m + 3 * q + z] = g;
                block[size_t(3 * q + z) * m + 3 * p + x] = g;
                block[size_t(3 * p + z) * m + 3 * q + x] = g;
                block[size_t(3 * q + x) * m + 3 * p + z] = g;
            }
    for (int j = 0; j < m; ++j) rhs[j] = acc.rhs[size_t(j)];
}

}  // namespace

CellSums cell_sums(const Eigen::Ref<const RowMatrixXi>& cp, const Eigen::Ref<const RowMatrixXd>& R,
                   const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                   const Eigen::Ref<const RowMatrix3>& v, const Eigen::Ref<const RowMatrix3>& Qy, int ncp,
                   int threads) {
    const Eigen::Index n = cp.rows();
    const int nloc = int(cp.cols());
    require(R.rows() == n && R.cols() == nloc, "cell sums: R must have the shape of cp");
    require(a.size() == n && b.size() == n && v.rows() == n && Qy.rows() == n,
            "cell sums: one a, b, v and Qy per point");
    require(nloc >= 1 && ncp >= 1, "cell sums: empty collocation rows");
    const CellGroups groups = group_by_cell(cp, ncp);
    const int nc = int(groups.first_point.size()), m = 3 * nloc;
    CellSums out;
    out.cp.resize(nc, nloc);
    out.blocks.resize(nc, Eigen::Index(m) * m);
    out.rhs.resize(nc, m);
    const Accumulate add = accumulator_for(nloc);
    // One cell at a time: its sums stay in the L1 cache while its points are added.
    parallel_for(nc, threads, [&](int c) {
        CellAccumulator acc(nloc);
        for (int j = groups.start[size_t(c)]; j < groups.start[size_t(c) + 1]; ++j) {
            const int i = groups.order[size_t(j)];
            const double q[6] = {a[i] + b[i] * v(i, 0) * v(i, 0), b[i] * v(i, 0) * v(i, 1),
                                 b[i] * v(i, 0) * v(i, 2),        a[i] + b[i] * v(i, 1) * v(i, 1),
                                 b[i] * v(i, 1) * v(i, 2),        a[i] + b[i] * v(i, 2) * v(i, 2)};
            const double qy[3] = {Qy(i, 0), Qy(i, 1), Qy(i, 2)};
            add(acc, R.data() + Eigen::Index(i) * R.outerStride(), nloc, q, qy);  // the point's row is contiguous
        }
        out.cp.row(c) = cp.row(groups.first_point[size_t(c)]);
        write_cell(acc, nloc, &out.blocks(c, 0), &out.rhs(c, 0));
    });
    return out;
}
}  // namespace dnurbs
