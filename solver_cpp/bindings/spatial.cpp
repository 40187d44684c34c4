// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the spatial queries (spatial.hpp). Shapes at this boundary:
//   points, queries, foot   (n, 3) float
//   params, start, previous (n, 2) float (u, v)
//   cp, R                   (n, nloc) int / float: collocation rows (frozen weights)
// The GIL is released while the queries run.
#include <cmath>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dnurbs/errors.hpp"
#include "dnurbs/spatial.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

ProjectionSettings settings_of(const std::pair<int, int>& samples, int max_iterations, double tolerance, int threads) {
    ProjectionSettings s;
    s.samples[0] = samples.first;
    s.samples[1] = samples.second;
    s.max_iterations = max_iterations;
    s.tolerance = tolerance;
    s.threads = threads;
    require(threads >= 1, "threads: must be at least 1");
    require(std::isfinite(tolerance) && tolerance >= 0, "tolerance: must be finite and >= 0");
    return s;
}

// The arrays are moved into numpy (no copy): a 20,000-point bicubic
// projection returns 7 MB (copying it cost a few % of the projection).
py::dict projection_dict(SurfaceProjection&& r) {
    py::dict d;
    d["params"] = py::cast(std::move(r.params));
    d["foot"] = py::cast(std::move(r.foot));
    d["distance"] = py::cast(std::move(r.distance));
    d["du"] = py::cast(std::move(r.du));
    d["dv"] = py::cast(std::move(r.dv));
    d["bound"] = py::cast(std::move(r.bound));
    d["cp"] = py::cast(std::move(r.cp));
    d["R"] = py::cast(std::move(r.R));
    d["iterations"] = py::cast(std::move(r.iterations));
    d["not_converged"] = r.not_converged;
    return d;
}

}  // namespace

void register_spatial(py::module_& m) {
    py::class_<PointTree>(m, "PointTree", "kd-tree (CGAL) over points (m, 3)")
        .def(py::init<const RowMatrix3&>(), py::arg("points"))
        .def_property_readonly("size", &PointTree::size)
        .def("nearest", [](const PointTree& t, const RowMatrix3& q, int threads) {
            Eigen::VectorXi idx;
            Eigen::VectorXd d2;
            {
                py::gil_scoped_release release;
                t.nearest(q, idx, d2, threads);
            }
            return py::make_tuple(idx, d2);
        }, py::arg("queries"), py::arg("threads") = 1, "(index (n,), squared distance (n,)) of the nearest point");

    m.def("closest_points", [](const Model& model, const RowMatrix3& points, const std::optional<RowMatrix2>& previous,
                               std::pair<int, int> samples, int max_iterations, double tolerance, int threads) {
        const ProjectionSettings s = settings_of(samples, max_iterations, tolerance, threads);
        SurfaceProjection r;
        {
            py::gil_scoped_release release;
            r = closest_points(model, points, previous ? &*previous : nullptr, s);
        }
        return projection_dict(std::move(r));
    }, py::arg("model"), py::arg("points"), py::arg("previous") = py::none(),
       py::arg("samples") = std::make_pair(0, 0), py::arg("max_iterations") = 30, py::arg("tolerance") = 1e-11,
       py::arg("threads") = 1,
       "closest material points of a surface to points (n, 3): dict params (n, 2), foot (n, 3), distance (n,), "
       "du, dv (n, 3) tangents s_u, s_v there, bound (n,) 1 = u / 2 = v on the domain's bound, cp, R (n, nloc) collocation rows, iterations (n,), "
       "not_converged");

    m.def("project_points", [](const Model& model, const RowMatrix3& points, const RowMatrix2& start,
                               int max_iterations, double tolerance, int threads) {
        const ProjectionSettings s = settings_of({0, 0}, max_iterations, tolerance, threads);
        SurfaceProjection r;
        {
            py::gil_scoped_release release;
            r = project_points(model, points, start, s);
        }
        return projection_dict(std::move(r));
    }, py::arg("model"), py::arg("points"), py::arg("start"), py::arg("max_iterations") = 30,
       py::arg("tolerance") = 1e-11, py::arg("threads") = 1, "bounded Newton projection from start (n, 2)");

    m.def("sample_surface", [](const Model& model, int nu, int nv) {
        RowMatrix2 params;
        RowMatrix3 points;
        sample_surface(model, nu, nv, params, points);
        return py::make_tuple(params, points);
    }, py::arg("model"), py::arg("nu"), py::arg("nv"), "(params (nu nv, 2), points (nu nv, 3)) on a regular grid");

    m.def("surface_points", [](const Model& model, const RowMatrix2& params) {
        RowMatrix3 points;
        RowMatrixXi cp;
        RowMatrixXd R;
        {
            py::gil_scoped_release release;
            surface_points(model, params, points, cp, R);
        }
        return py::make_tuple(std::move(points), std::move(cp), std::move(R));
    }, py::arg("model"), py::arg("params"), "(points (n, 3), cp (n, nloc), R (n, nloc)) at params (n, 2)");
    // Eigen::Ref: numpy arrays of the right layout are read in place, not copied.
    m.def("cell_sums", [](const Eigen::Ref<const RowMatrixXi>& cp, const Eigen::Ref<const RowMatrixXd>& R,
                          const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                          const Eigen::Ref<const RowMatrix3>& v, const Eigen::Ref<const RowMatrix3>& Qy, int ncp,
                          int threads) {
        require(threads >= 1, "threads: must be at least 1");
        CellSums r;
        {
            py::gil_scoped_release release;
            r = cell_sums(cp, R, a, b, v, Qy, ncp, threads);
        }
        return py::make_tuple(std::move(r.cp), std::move(r.blocks), std::move(r.rhs));
    }, py::arg("cp"), py::arg("R"), py::arg("a"), py::arg("b"), py::arg("v"), py::arg("Qy"), py::arg("ncp"),
       py::arg("threads") = 1,
       "per-cell sums of the fit's Gauss-Newton step: (cp (ncell, nloc), blocks (ncell, (3 nloc)^2) = "
       "Σ (R Rᵀ) ⊗ (a I + b v vᵀ), rhs (ncell, 3 nloc) = Σ R ⊗ Qy); unknowns 3 l + x");
}
