// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the analytic surfaces and the rolling-ball contact
// (analytic_surface.hpp, ball_contact.hpp). Shapes at this boundary:
//   origin, x, y, z, axis   (3,) float
//   derivatives, frame      (6, 3) float: rows S, S_u, S_v, S_uu, S_uv, S_vv /
//                           S, n, S_u, S_v, n_u, n_v
//   guess, x                (4,) float (u1, v1, u2, v2)
//   points                  (5, 3) float: rows centre, p1, n1, p2, n2
// Bad input raises ValueError; a contact that is not found is a status string
// ("singular", "left", "stalled", "degenerate"), never an exception.
#include <cmath>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/ball_contact.hpp"
#include "dnurbs/errors.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

using Rows6 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
using Rows5 = Eigen::Matrix<double, 5, 3, Eigen::RowMajor>;

// FreeCAD's type names (type(face.Surface).__name__).
SurfaceKind kind_of(const std::string& name) {
    if (name == "Plane") return SurfaceKind::Plane;
    if (name == "Cylinder") return SurfaceKind::Cylinder;
    if (name == "Cone") return SurfaceKind::Cone;
    if (name == "Sphere") return SurfaceKind::Sphere;
    if (name == "Toroid") return SurfaceKind::Torus;
    throw InvalidArgument("analytic surface: kind must be Plane, Cylinder, Cone, Sphere or Toroid, got '" +
                          name + "'");
}

const char* status_name(NewtonStatus s) {
    switch (s) {
    case NewtonStatus::Converged: return "converged";
    case NewtonStatus::Singular: return "singular";
    case NewtonStatus::Left: return "left";
    case NewtonStatus::Stalled: return "stalled";
    case NewtonStatus::Degenerate: return "degenerate";
    }
    return "degenerate";
}

}  // namespace

void register_contact(py::module_& m) {
    py::class_<AnalyticSurface>(m, "AnalyticSurface",
                                "plane, cylinder, cone, sphere or torus in OCCT's parametrization")
        .def(py::init([](const std::string& kind, const Eigen::Vector3d& origin, const Eigen::Vector3d& x,
                         const Eigen::Vector3d& y, const Eigen::Vector3d& z, double radius, double second,
                         double sign) {
                 return AnalyticSurface(kind_of(kind), origin, x, y, z, radius, second, sign);
             }),
             py::arg("kind"), py::arg("origin"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("radius") = 0.0,
             py::arg("second") = 0.0, py::arg("sign") = 1.0,
             "second: the torus' minor radius or the cone's semi-angle (rad); sign -1 on a Reversed face")
        .def_property_readonly("sign", &AnalyticSurface::sign)
        .def("derivatives", [](const AnalyticSurface& s, double u, double v) {
            const SurfaceDerivatives d = s.derivatives(u, v);
            Rows6 out;
            out << d.s.transpose(), d.su.transpose(), d.sv.transpose(), d.suu.transpose(), d.suv.transpose(),
                d.svv.transpose();
            return out;
        }, py::arg("u"), py::arg("v"), "(6, 3): S, S_u, S_v, S_uu, S_uv, S_vv")
        .def("frame", [](const AnalyticSurface& s, double u, double v) -> py::object {
            OrientedFrame f;
            if (!s.frame(u, v, f)) return py::none();
            Rows6 out;
            out << f.s.transpose(), f.n.transpose(), f.su.transpose(), f.sv.transpose(), f.nu.transpose(),
                f.nv.transpose();
            return py::cast(out);
        }, py::arg("u"), py::arg("v"), "(6, 3): S, n, S_u, S_v, n_u, n_v (outward n); None where S_u x S_v = 0");

    m.def("solve_ball", [](const AnalyticSurface& s1, const AnalyticSurface& s2, double radius, double side,
                           const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, const Eigen::Vector4d& guess,
                           double tol, int max_iter) {
        require(std::isfinite(radius) && radius > 0, "solve_ball: radius must be finite and > 0");
        require(side == 1.0 || side == -1.0, "solve_ball: side must be +1 or -1");
        require(origin.allFinite() && axis.allFinite(), "solve_ball: origin and axis must be finite");
        require(guess.allFinite(), "solve_ball: guess contains NaN or infinite values");
        require(std::isfinite(tol) && tol >= 0, "solve_ball: tol must be finite and >= 0");
        require(max_iter >= 0, "solve_ball: max_iter must be >= 0");
        const BallContactResult r = solve_ball(s1, s2, radius, side, origin, axis, guess, tol, max_iter);
        Rows5 points;
        if (r.newton.status == NewtonStatus::Converged)
            points << r.center.transpose(), r.p1.transpose(), r.n1.transpose(), r.p2.transpose(), r.n2.transpose();
        else
            points.setConstant(std::nan(""));
        return py::make_tuple(status_name(r.newton.status), Eigen::Vector4d(r.newton.x), r.newton.residual, points);
    }, py::arg("s1"), py::arg("s2"), py::arg("radius"), py::arg("side"), py::arg("origin"), py::arg("axis"),
       py::arg("guess"), py::arg("tol"), py::arg("max_iter"),
       "(status, x (4,), |residual|, points (5, 3): centre, p1, n1, p2, n2); tol absolute (mm)");
}
