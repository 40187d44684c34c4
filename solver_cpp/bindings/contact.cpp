// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the analytic surfaces, the oriented B-spline surfaces, the
// rolling-ball contact and the corner ball (analytic_surface.hpp,
// contact_surface.hpp, ball_contact.hpp, corner_ball.hpp).
// A contact surface is an AnalyticSurface or an OrientedBSplineSurface (a
// BSplineSurface with the face's orientation sign); any mix of the two.
// Shapes at this boundary:
//   origin, x, y, z, axis   (3,) float
//   derivatives, frame      (6, 3) float: rows S, S_u, S_v, S_uu, S_uv, S_vv /
//                           S, n, S_u, S_v, n_u, n_v
//   guess, x                (4,) float (u1, v1, u2, v2); corner ball (6,) (u1 ... v3)
//   points                  (5, 3) float: rows centre, p1, n1, p2, n2;
//                           corner ball (7, 3): centre, p1, p2, p3, n1, n2, n3
// Bad input raises ValueError; a contact that is not found is a status string
// ("singular", "left", "stalled", "degenerate"), never an exception.
#include <cmath>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "derivative_rows.hpp"
#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/ball_contact.hpp"
#include "dnurbs/contact_surface.hpp"
#include "dnurbs/corner_ball.hpp"
#include "dnurbs/errors.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

using dnurbs_bindings::Rows6;
using dnurbs_bindings::derivative_rows;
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

void check_ball(double radius, double side, double tol, int max_iter, bool guess_finite, const char* what) {
    const std::string name(what);
    require(std::isfinite(radius) && radius > 0, name + ": radius must be finite and > 0");
    require(side == 1.0 || side == -1.0, name + ": side must be +1 or -1");
    require(guess_finite, name + ": guess contains NaN or infinite values");
    require(std::isfinite(tol) && tol >= 0, name + ": tol must be finite and >= 0");
    require(max_iter >= 0, name + ": max_iter must be >= 0");
}

// The AnalyticSurface or OrientedBSplineSurface behind a Python object (it
// stays alive for the call: the caller holds it).
ContactSurface contact_surface(py::handle s, const char* what) {
    if (py::isinstance<AnalyticSurface>(s)) return ContactSurface(s.cast<const AnalyticSurface&>());
    if (py::isinstance<OrientedBSpline>(s)) return ContactSurface(s.cast<const OrientedBSpline&>());
    throw InvalidArgument(std::string(what) + ": expected an AnalyticSurface or an OrientedBSplineSurface");
}

Rows6 frame_rows(const OrientedFrame& f) {
    Rows6 out;
    out << f.s.transpose(), f.n.transpose(), f.su.transpose(), f.sv.transpose(), f.nu.transpose(),
        f.nv.transpose();
    return out;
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
            return derivative_rows(s.derivatives(u, v));
        }, py::arg("u"), py::arg("v"), "(6, 3): S, S_u, S_v, S_uu, S_uv, S_vv")
        .def("frame", [](const AnalyticSurface& s, double u, double v) -> py::object {
            OrientedFrame f;
            if (!s.frame(u, v, f)) return py::none();
            return py::cast(frame_rows(f));
        }, py::arg("u"), py::arg("v"), "(6, 3): S, n, S_u, S_v, n_u, n_v (outward n); None where S_u x S_v = 0");

    py::class_<OrientedBSpline>(m, "OrientedBSplineSurface",
                                "a BSplineSurface with a face's orientation (the contact solvers' evaluator)")
        .def(py::init([](const BSplineSurface& s, double sign) { return OrientedBSpline(s, sign); }),
             py::arg("surface"), py::arg("sign") = 1.0, "sign -1 on a Reversed face (the surface is copied)")
        .def_property_readonly("sign", &OrientedBSpline::sign)
        .def("frame", [](const OrientedBSpline& s, double u, double v) -> py::object {
            OrientedFrame f;
            if (!s.frame(u, v, f)) return py::none();
            return py::cast(frame_rows(f));
        }, py::arg("u"), py::arg("v"), "(6, 3): S, n, S_u, S_v, n_u, n_v (outward n); None where S_u x S_v = 0");

    m.def("solve_ball", [](py::handle s1, py::handle s2, double radius, double side,
                           const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, const Eigen::Vector4d& guess,
                           double tol, int max_iter) {
        require(origin.allFinite() && axis.allFinite(), "solve_ball: origin and axis must be finite");
        check_ball(radius, side, tol, max_iter, guess.allFinite(), "solve_ball");
        const BallContactResult r = solve_ball(contact_surface(s1, "solve_ball: s1"),
                                               contact_surface(s2, "solve_ball: s2"), radius, side, origin, axis, guess, tol, max_iter);
        Rows5 points;
        if (r.newton.status == NewtonStatus::Converged)
            points << r.center.transpose(), r.p1.transpose(), r.n1.transpose(), r.p2.transpose(), r.n2.transpose();
        else
            points.setConstant(std::nan(""));
        return py::make_tuple(status_name(r.newton.status), Eigen::Vector4d(r.newton.x), r.newton.residual, points);
    }, py::arg("s1"), py::arg("s2"), py::arg("radius"), py::arg("side"), py::arg("origin"), py::arg("axis"),
       py::arg("guess"), py::arg("tol"), py::arg("max_iter"),
       "(status, x (4,), |residual|, points (5, 3): centre, p1, n1, p2, n2); tol absolute (mm)");

    m.def("solve_corner_ball", [](py::handle s1, py::handle s2, py::handle s3,
                                  double radius, double side, const Eigen::Matrix<double, 6, 1>& guess, double tol,
                                  int max_iter) {
        check_ball(radius, side, tol, max_iter, guess.allFinite(), "corner_ball");
        const CornerBallResult r = solve_corner_ball(
            {contact_surface(s1, "corner_ball: s1"), contact_surface(s2, "corner_ball: s2"),
             contact_surface(s3, "corner_ball: s3")}, radius, side, guess, tol, max_iter);
        Eigen::Matrix<double, 7, 3, Eigen::RowMajor> points;
        points.setConstant(std::nan(""));
        if (r.newton.status == NewtonStatus::Converged) {
            points.row(0) = r.centre.transpose();
            for (int i = 0; i < 3; ++i) {
                points.row(1 + i) = r.points[size_t(i)].transpose();
                points.row(4 + i) = r.normals[size_t(i)].transpose();
            }
        }
        return py::make_tuple(status_name(r.newton.status), Eigen::Matrix<double, 6, 1>(r.newton.x),
                              r.newton.residual, points);
    }, py::arg("s1"), py::arg("s2"), py::arg("s3"), py::arg("radius"), py::arg("side"), py::arg("guess"),
       py::arg("tol"), py::arg("max_iter"),
       "(status, x (6,), |residual|, points (7, 3): centre, p1, p2, p3, n1, n2, n3); tol absolute (mm)");
}
