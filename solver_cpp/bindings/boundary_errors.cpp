// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the blend boundary checks (boundary_errors.hpp).
// Shapes at this boundary:
//   poles     (nu, nv, 3) float, the blend's net (non-rational: unit weights
//             of the core's BSplineSurface, bspline_surface.hpp)
//   u_knots   solver convention (basis.hpp): the full vector, or the n + 1 flat
//             knots of one period when u_periodic; v_knots the full vector
//   t         (m,) float, the spine parameters checked
//   face1/2   AnalyticSurface (v = 0 / v = 1 side), with the face's sign
//   returns   (errors (m, 3): gap, angle, r_dk;  ok (m,) bool)
// Bad input raises ValueError; a sample whose check the Python path would have
// to do itself (a vanishing normal or tangent) has ok False, errors NaN.
#include <cmath>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "derivative_rows.hpp"
#include "dnurbs/boundary_errors.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/surface_projection.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

using Net = py::array_t<double, py::array::c_style | py::array::forcecast>;

SplineDirection direction(const std::vector<double>& knots, int degree, int count, bool periodic, const char* name) {
    try {
        return SplineDirection(knots, degree, count, periodic);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(std::string("blend_boundary_errors: ") + e.what() + " (direction " + name + ")");
    }
}

// The blend net as the core's B-spline surface: unit weights (its polynomial
// path), sums relative to the span's first pole (bspline_surface.hpp).
BSplineSurface blend_surface(const Net& poles, const std::vector<double>& u_knots, int u_degree, bool u_periodic,
                             const std::vector<double>& v_knots, int v_degree) {
    require(poles.ndim() == 3 && poles.shape(2) == 3, "blend_boundary_errors: poles must be (nu, nv, 3)");
    const int nu = int(poles.shape(0)), nv = int(poles.shape(1));
    using RowPoles = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    const Eigen::Map<const RowPoles> p(poles.data(), Eigen::Index(nu) * nv, 3);
    require(p.allFinite(), "blend_boundary_errors: poles contain NaN or infinite values");
    SplineDirection u = direction(u_knots, u_degree, nu, u_periodic, "u");
    SplineDirection v = direction(v_knots, v_degree, nv, false, "v");
    return BSplineSurface(std::move(u), std::move(v), p, Eigen::VectorXd::Ones(p.rows()),
                          BSplineSurface::Sums::SpanRelative);
}

}  // namespace

void register_boundary_errors(py::module_& m) {
    m.def("blend_boundary_errors", [](const Net& poles, const std::vector<double>& u_knots, int u_degree,
                                      bool u_periodic, const std::vector<double>& v_knots, int v_degree,
                                      const std::vector<double>& t, const AnalyticSurface& face1,
                                      const AnalyticSurface& face2, double offset, double radius, bool g2) {
        const BSplineSurface blend = blend_surface(poles, u_knots, u_degree, u_periodic, v_knots, v_degree);
        for (double tk : t) require(std::isfinite(tk), "blend_boundary_errors: t contains NaN or infinite values");
        require(std::isfinite(offset), "blend_boundary_errors: offset must be finite");
        require(std::isfinite(radius) && radius >= 0, "blend_boundary_errors: radius must be finite and >= 0");
        BoundaryCheck check;
        check.face[0] = &face1;
        check.face[1] = &face2;
        check.offset = offset;
        check.radius = radius;
        check.g2 = g2;
        std::vector<BoundaryError> found;
        {
            py::gil_scoped_release release;
            found = boundary_errors(blend, t, check);
        }
        Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> errors(Eigen::Index(found.size()), 3);
        py::array_t<bool> ok(py::ssize_t(found.size()));
        auto flags = ok.mutable_unchecked<1>();
        for (size_t k = 0; k < found.size(); ++k) {
            const BoundaryError& e = found[k];
            flags(py::ssize_t(k)) = e.ok;
            if (e.ok)
                errors.row(Eigen::Index(k)) << e.gap, e.angle, e.r_dk;
            else
                errors.row(Eigen::Index(k)).setConstant(std::nan(""));
        }
        return py::make_tuple(errors, ok);
    }, py::arg("poles"), py::arg("u_knots"), py::arg("u_degree"), py::arg("u_periodic"), py::arg("v_knots"),
       py::arg("v_degree"), py::arg("t"), py::arg("face1"), py::arg("face2"), py::arg("offset"), py::arg("radius"),
       py::arg("g2"),
       "(errors (m, 3): gap, angle, r_dk; ok (m,)) of the blend's boundaries v = 0, 1 at u = t against the faces");

    m.def("spline_surface_derivatives", [](const Net& poles, const std::vector<double>& u_knots, int u_degree,
                                           bool u_periodic, const std::vector<double>& v_knots, int v_degree,
                                           double u, double v) {
        require(std::isfinite(u) && std::isfinite(v), "spline_surface_derivatives: u and v must be finite");
        const SurfaceDerivatives d =
            blend_surface(poles, u_knots, u_degree, u_periodic, v_knots, v_degree).derivatives(u, v);
        return dnurbs_bindings::derivative_rows(d);
    }, py::arg("poles"), py::arg("u_knots"), py::arg("u_degree"), py::arg("u_periodic"), py::arg("v_knots"),
       py::arg("v_degree"), py::arg("u"), py::arg("v"), "(6, 3): S, S_u, S_v, S_uu, S_uv, S_vv of the blend net");

    m.def("foot_parameters", [](const AnalyticSurface& s, const Eigen::Vector3d& x) {
        require(x.allFinite(), "foot_parameters: point must be finite");
        return Eigen::Vector2d(foot_parameters(s, x));
    }, py::arg("surface"), py::arg("point"), "(u, v) of the foot point (closed form, OpenCASCADE's ElSLib)");
}
