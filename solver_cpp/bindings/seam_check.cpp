// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the B-spline surface evaluator and the seam measurement
// (bspline_surface.hpp, foot_point.hpp, seam_check.hpp).  Shapes at this
// boundary:
//   poles_weights      nested sequence (nu, nv, 4): x, y, z, w per pole, as
//                      Part.BSplineSurface.getPolesAndWeights() returns it
//   knots, mults       OpenCASCADE's distinct knots and multiplicities
//   derivatives        (6, 3) float: rows S, S_u, S_v, S_uu, S_uv, S_vv
//   points, tangents   sequence of n 3-vectors (FreeCAD.Vector or sequences)
//   starts_a, starts_b sequence of n 2-vectors (FreeCAD.Vector2d or sequences)
// Bad input raises ValueError; a seam the compiled path cannot measure is a
// status string ("no_foot", "degenerate", "non_finite"), never an exception.
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "derivative_rows.hpp"
#include "dnurbs/analytic_surface.hpp"
#include "dnurbs/bspline_surface.hpp"
#include "dnurbs/errors.hpp"
#include "dnurbs/foot_point.hpp"
#include "dnurbs/seam_check.hpp"

namespace py = pybind11;
using namespace dnurbs;

namespace {

using dnurbs_bindings::derivative_rows;

double as_double(PyObject* o, const std::string& what) {
    const double x = PyFloat_AsDouble(o);
    if (x == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        throw InvalidArgument(what + ": expected numbers");
    }
    return x;
}

// The first `dim` components of a vector: a tuple or list, any other sequence
// (FreeCAD's Vector, a numpy row), else by x, y, z attributes (Vector2d).  (The CPython calls
// directly: a seam reads a few hundred of them.)
void read_vector(PyObject* item, int dim, double* out, const std::string& what) {
    static PyObject* names[3] = {PyUnicode_InternFromString("x"), PyUnicode_InternFromString("y"),
                                 PyUnicode_InternFromString("z")};
    if (PyTuple_Check(item) || PyList_Check(item)) {
        if (!(PySequence_Fast_GET_SIZE(item) >= dim))
            throw InvalidArgument(what + ": each entry must have " + std::to_string(dim) + " components");
        for (int c = 0; c < dim; ++c) out[c] = as_double(PySequence_Fast_GET_ITEM(item, c), what);
        return;
    }
    // FreeCAD's Vector indexes faster than it looks up attributes; Vector2d only has
    // the attributes
    const bool indexed = PySequence_Check(item);
    for (int c = 0; c < dim; ++c) {
        py::object value = py::reinterpret_steal<py::object>(indexed ? PySequence_GetItem(item, c)
                                                                     : PyObject_GetAttr(item, names[c]));
        if (!value) {
            PyErr_Clear();
            throw InvalidArgument(what + ": each entry must have " + std::to_string(dim) + " components");
        }
        out[c] = as_double(value.ptr(), what);
    }
}

// A sequence as a borrowed list or tuple (PySequence_Fast).
py::object fast_sequence(py::handle seq, const std::string& what) {
    PyObject* fast = PySequence_Fast(seq.ptr(), "");
    if (!fast) {
        PyErr_Clear();
        throw InvalidArgument(what + ": expected a sequence");
    }
    return py::reinterpret_steal<py::object>(fast);
}

template <int Dim>
Eigen::Matrix<double, Eigen::Dynamic, Dim> read_vectors(py::handle seq, const std::string& what) {
    py::object fast = fast_sequence(seq, what);
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(fast.ptr());
    Eigen::Matrix<double, Eigen::Dynamic, Dim> out(Eigen::Index(n), Dim);
    double buf[3];
    for (Py_ssize_t k = 0; k < n; ++k) {
        read_vector(PySequence_Fast_GET_ITEM(fast.ptr(), k), Dim, buf, what);
        for (int c = 0; c < Dim; ++c) out(Eigen::Index(k), c) = buf[c];
    }
    return out;
}

// OpenCASCADE's distinct knots and multiplicities -> the solver's flat knots
// (basis.hpp; _convert_knots.occt_to_flat): all of them when open, one period
// (the last knot once) when periodic.
std::vector<double> flat_knots(const std::vector<double>& knots, const std::vector<int>& mults, bool periodic,
                               const char* what) {
    require(knots.size() >= 2 && mults.size() == knots.size(),
            std::string(what) + ": knots and multiplicities must have the same length (>= 2)");
    std::vector<double> flat;
    const size_t last = periodic ? knots.size() - 1 : knots.size();
    for (size_t i = 0; i < last; ++i) {
        if (!(mults[i] >= 1))
            throw InvalidArgument(std::string(what) + ": multiplicities must be >= 1");
        flat.insert(flat.end(), size_t(mults[i]), knots[i]);
    }
    if (periodic) flat.push_back(knots.back());
    return flat;
}

BSplineSurface make_bspline(py::handle poles_weights, const std::vector<double>& knots_u,
                            const std::vector<int>& mults_u, const std::vector<double>& knots_v,
                            const std::vector<int>& mults_v, int degree_u, int degree_v, bool periodic_u,
                            bool periodic_v) {
    const std::string what = "bspline surface: poles_weights";
    py::object rows = fast_sequence(poles_weights, what);
    const Py_ssize_t nu = PySequence_Fast_GET_SIZE(rows.ptr());
    require(nu > 0, what + ": no poles");
    Py_ssize_t nv = 0;
    std::vector<Eigen::Vector4d> net;
    for (Py_ssize_t i = 0; i < nu; ++i) {
        py::object row = fast_sequence(PySequence_Fast_GET_ITEM(rows.ptr(), i), what);
        if (i == 0) nv = PySequence_Fast_GET_SIZE(row.ptr());
        if (!(PySequence_Fast_GET_SIZE(row.ptr()) == nv && nv > 0))
            throw InvalidArgument(what + ": rows of different lengths");
        for (Py_ssize_t j = 0; j < nv; ++j) {
            py::object pole = fast_sequence(PySequence_Fast_GET_ITEM(row.ptr(), j), what);
            if (!(PySequence_Fast_GET_SIZE(pole.ptr()) == 4))
                throw InvalidArgument(what + ": each pole must be (x, y, z, w)");
            Eigen::Vector4d q;
            for (int k = 0; k < 4; ++k) q[k] = as_double(PySequence_Fast_GET_ITEM(pole.ptr(), k), what);
            net.push_back(q);
        }
    }
    Eigen::Matrix<double, Eigen::Dynamic, 3> poles(Eigen::Index(net.size()), 3);
    Eigen::VectorXd weights(Eigen::Index(net.size()));
    for (size_t k = 0; k < net.size(); ++k) {
        poles.row(Eigen::Index(k)) = net[k].head<3>().transpose();
        weights[Eigen::Index(k)] = net[k][3];
    }
    auto direction = [](const std::vector<double>& knots, const std::vector<int>& mults, int degree, size_t n,
                        bool periodic, const char* name) {
        try {
            return SplineDirection(flat_knots(knots, mults, periodic, name), degree, int(n), periodic);
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(std::string(name) + ": " + e.what());
        }
    };
    return BSplineSurface(direction(knots_u, mults_u, degree_u, size_t(nu), periodic_u, "bspline surface (u)"),
                          direction(knots_v, mults_v, degree_v, size_t(nv), periodic_v, "bspline surface (v)"), poles, weights);
}

FaceSurface face_surface(py::handle s, const char* what) {
    if (py::isinstance<AnalyticSurface>(s)) return FaceSurface(s.cast<const AnalyticSurface&>());
    if (py::isinstance<BSplineSurface>(s)) return FaceSurface(s.cast<const BSplineSurface&>());
    throw InvalidArgument(std::string(what) + ": expected an AnalyticSurface or a BSplineSurface");
}

const char* status_name(SeamStatus s) {
    switch (s) {
    case SeamStatus::Measured: return "measured";
    case SeamStatus::NoFoot: return "no_foot";
    case SeamStatus::Degenerate: return "degenerate";
    case SeamStatus::NonFinite: return "non_finite";
    }
    return "non_finite";
}

}  // namespace

void register_seam_check(py::module_& m) {
    py::class_<BSplineSurface>(m, "BSplineSurface",
                               "Part.BSplineSurface's evaluation (OpenCASCADE's pole numbering), rational or not")
        .def(py::init(&make_bspline), py::arg("poles_weights"), py::arg("knots_u"), py::arg("mults_u"),
             py::arg("knots_v"), py::arg("mults_v"), py::arg("degree_u"), py::arg("degree_v"),
             py::arg("periodic_u") = false, py::arg("periodic_v") = false,
             "poles_weights (nu, nv, 4) as getPolesAndWeights(); knots and mults as getUKnots() / "
             "getUMultiplicities(); degree at most 25, a periodic direction at most 5")
        .def_property_readonly("rational", &BSplineSurface::rational)
        .def("derivatives", [](const BSplineSurface& s, double u, double v) {
            return derivative_rows(s.derivatives(u, v));
        }, py::arg("u"), py::arg("v"), "(6, 3): S, S_u, S_v, S_uu, S_uv, S_vv");

    m.def("foot_point", [](py::handle surface, const Eigen::Vector3d& x, double u, double v) -> py::object {
        require(x.allFinite() && std::isfinite(u) && std::isfinite(v), "foot_point: point and start must be finite");
        FootPoint f;
        if (!foot_point(face_surface(surface, "foot_point"), x, u, v, f)) return py::none();
        return py::make_tuple(f.u, f.v, Eigen::Vector3d(f.point));
    }, py::arg("surface"), py::arg("x"), py::arg("u"), py::arg("v"),
       "(u, v, foot (3,)) of x on the surface from the start (u, v), or None (not converged)");

    m.def("measure_seam", [](py::handle surface_a, double sign_a, py::handle surface_b, double sign_b,
                             py::handle points, py::handle tangents, py::handle starts_a, py::handle starts_b,
                             double smooth_cos) {
        SeamSamples s;
        s.points = read_vectors<3>(points, "seam: points");
        s.tangents = read_vectors<3>(tangents, "seam: tangents");
        s.starts_a = read_vectors<2>(starts_a, "seam: starts_a");
        s.starts_b = read_vectors<2>(starts_b, "seam: starts_b");
        const SeamSide a{face_surface(surface_a, "seam: surface_a"), sign_a};
        const SeamSide b{face_surface(surface_b, "seam: surface_b"), sign_b};
        const SeamMeasure r = measure_seam(a, b, s, smooth_cos);
        py::dict d;
        d["status"] = status_name(r.status);
        d["sample"] = r.sample;
        d["gap"] = r.gap;
        d["angle"] = r.angle;
        d["smooth"] = r.smooth;
        d["dk"] = r.smooth ? py::object(py::float_(r.dk)) : py::object(py::none());
        d["kappa_a"] = r.kappa_a;
        d["kappa_b"] = r.kappa_b;
        return d;
    }, py::arg("surface_a"), py::arg("sign_a"), py::arg("surface_b"), py::arg("sign_b"), py::arg("points"),
       py::arg("tangents"), py::arg("starts_a"), py::arg("starts_b"), py::arg("smooth_cos"),
       "dict: status, sample, gap (mm), angle (deg), smooth, dk (1/mm or None), kappa_a, kappa_b (per sample)");
}
