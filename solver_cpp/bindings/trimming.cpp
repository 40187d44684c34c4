// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of trimming (§7.2). Shapes at this boundary:
//   loops     list of (k_i, 2) polygons (u, v), outer loop first, then holes
//   domain    (2, 2) rows: lower and upper corner (u, v) of the parameter rectangle
//   points    (k, 2) -> sides (k,) int: +1 inside the material, -1 outside, 0 on a loop
//   boxes     (n, 4) rows (lo_u, lo_v, hi_u, hi_v) -> n tuples
//             (points (k, 2), weights (k,), status, cells, slices, triangles)
// InvalidArgument -> ValueError.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dnurbs/errors.hpp"
#include "dnurbs/trimming.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

LeafRule parse_leaf(const std::string& name) {
    if (name == "slices") return LeafRule::Slices;
    if (name == "triangles") return LeafRule::Triangles;
    if (name == "points") return LeafRule::Points;
    throw InvalidArgument("leaf: unknown leaf rule '" + name + "' (use 'slices', 'triangles' or 'points')");
}

}  // namespace

void register_trimming(py::module_& m) {
    py::class_<TrimRegion>(m, "TrimRegion")
        .def(py::init([](const std::vector<Eigen::MatrixXd>& loops, const Eigen::Matrix2d& domain, double tol) {
                 return std::make_unique<TrimRegion>(loops, domain, tol);
             }),
             py::arg("loops"), py::arg("domain"), py::arg("tol"))
        .def_property_readonly("loop_count", &TrimRegion::loop_count)
        .def("loop", &TrimRegion::loop, "(k, 2) vertices, outer loop counter-clockwise, holes clockwise")
        .def_property_readonly("area", &TrimRegion::area)
        .def_property_readonly("domain", &TrimRegion::domain)
        .def("side", &TrimRegion::side, py::arg("u"), py::arg("v"))
        .def("sides", [](const TrimRegion& r, const Eigen::MatrixXd& pts) {
            py::gil_scoped_release release;
            return r.sides(pts);
        })
        .def("cuts", [](const TrimRegion& r, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
            const double l[2] = {lo[0], lo[1]}, h[2] = {hi[0], hi[1]};
            return r.cuts(l, h);
        })
        .def("rules", [](const TrimRegion& r, const Eigen::MatrixXd& boxes, const std::array<int, 2>& nq, int depth,
                         const std::string& leaf, int triangle_degree, int extra_depth, int threads) {
            TrimRuleOptions opt;
            opt.nq[0] = nq[0];
            opt.nq[1] = nq[1];
            opt.depth = depth;
            opt.leaf = parse_leaf(leaf);
            opt.triangle_degree = triangle_degree;
            opt.extra_depth = extra_depth;
            std::vector<TrimRule> rules;
            {
                py::gil_scoped_release release;
                rules = trim_rules(r, boxes, opt, threads);
            }
            py::list out;
            for (const TrimRule& t : rules)
                out.append(py::make_tuple(t.points, t.weights, t.status, t.cells, t.slices, t.triangles));
            return out;
        }, py::arg("boxes"), py::arg("nq"), py::arg("depth"), py::arg("leaf"), py::arg("triangle_degree"),
           py::arg("extra_depth") = 4, py::arg("threads") = 1);
}
