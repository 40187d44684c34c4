// SPDX-License-Identifier: GPL-3.0-or-later
// pybind11 glue of the D-NURBS core. Shapes at this boundary:
//   p            (4 ncp,)        [x, y, z, w] per control point, row-major net
//   knots        list of 1-D arrays, one per parameter (solver convention)
//   evaluate     (nterms, 3)     value, first and second derivatives
//   jacobian     (3, 4 ncp)
//   matrices     scipy.sparse (4 N, 4 N)
// C++ InvalidArgument -> ValueError, NumericalError -> RuntimeError.
#include <malloc.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dnurbs/errors.hpp"
#include "dnurbs/reduce.hpp"
#include "dnurbs/simulation.hpp"

namespace py = pybind11;
using namespace dnurbs;

void register_spatial(py::module_& m);  // bindings/spatial.cpp
void register_trimming(py::module_& m);  // bindings/trimming.cpp
void register_contact(py::module_& m);   // bindings/contact.cpp
void register_boundary_errors(py::module_& m);  // bindings/boundary_errors.cpp
void register_seam_check(py::module_& m);  // bindings/seam_check.cpp

namespace {

Model make_model(const std::vector<std::vector<double>>& knots, const std::vector<int>& degrees,
                 const std::vector<int>& counts, const std::vector<bool>& periodic, const Eigen::VectorXd& p) {
    const size_t D = knots.size();
    require(D >= 1 && D <= 3 && degrees.size() == D && counts.size() == D && periodic.size() == D,
            "model: knots, degrees, counts and periodic flags must have one entry per parameter");
    std::vector<KnotVector> bases;
    const char* names[] = {"u", "v", "w"};
    for (size_t d = 0; d < D; ++d) {
        try {
            bases.emplace_back(knots[d], degrees[d], counts[d], periodic[d]);
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(std::string(e.what()) + (D > 1 ? std::string(" (direction ") + names[d] + ")" : ""));
        }
    }
    return Model(std::move(bases), p);
}

std::vector<double> params_of(const Model& m, const std::vector<double>& params) {
    require(int(params.size()) == m.dim(), "parameters: expected " + std::to_string(m.dim()) + " values");
    std::vector<double> out(params);
    out.resize(3, 0.0);
    return out;
}

Material make_material(double mu, double gamma, const std::vector<double>& alpha, const std::vector<double>& beta) {
    Material m;
    m.mu = mu;
    m.gamma = gamma;
    require(alpha.size() <= 3 && beta.size() <= 6, "material: too many tension or rigidity values");
    for (size_t i = 0; i < 3; ++i) m.alpha[i] = i < alpha.size() ? alpha[i] : 0.0;
    for (size_t i = 0; i < 6; ++i) m.beta[i] = i < beta.size() ? beta[i] : 0.0;
    return m;
}

std::vector<Patch> make_patches(const std::vector<Model>& models, const std::vector<Material>& mats,
                                const std::vector<std::vector<int>>& nq) {
    require(!models.empty(), "simulation: no model given");
    require(mats.size() == models.size(), "simulation: one material per model expected");
    require(nq.empty() || nq.size() == models.size(), "quadrature: one entry per model expected");
    std::vector<Patch> patches;
    for (size_t k = 0; k < models.size(); ++k) {
        std::array<int, 3> n{{0, 0, 0}};
        if (!nq.empty())
            for (size_t d = 0; d < nq[k].size() && d < 3; ++d) n[d] = nq[k][d];
        patches.emplace_back(models[k], mats[k], n);
    }
    return patches;
}

py::dict step_dict(const StepReport& r) {
    py::dict d;
    d["steps"] = r.steps;
    d["cg_iterations"] = r.cg_iterations;
    d["max_cg_iterations"] = r.max_cg_iterations;
    d["substeps"] = r.substeps;
    d["residual"] = r.residual;
    d["drift"] = r.drift;
    d["drift_history"] = r.drift_history;
    return d;
}

}  // namespace

PYBIND11_MODULE(_dnurbs, m) {
    m.doc() = "D-NURBS core (Terzopoulos & Qin 1994)";
    // Every step allocates work vectors of a few hundred kB: keep freed heap
    // and large blocks in the process instead of returning them to the
    // system and faulting them in again on the next step.
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    m.attr("ABI_VERSION") = 4;
    register_spatial(m);
    register_trimming(m);
    register_contact(m);
    register_boundary_errors(m);
    register_seam_check(m);
    py::register_exception_translator([](std::exception_ptr ep) {
        try {
            if (ep) std::rethrow_exception(ep);
        } catch (const NumericalError& e) {
            PyErr_SetString(PyExc_RuntimeError, e.what());
        }
    });

    py::class_<Model>(m, "Model")
        .def(py::init(&make_model), py::arg("knots"), py::arg("degrees"), py::arg("counts"), py::arg("periodic"),
             py::arg("p"))
        .def_property_readonly("dim", &Model::dim)
        .def_property_readonly("ncp", &Model::ncp)
        .def_property("p", [](const Model& s) { return s.p(); }, &Model::set_p)
        .def("degree", [](const Model& s, int d) { return s.basis(d).degree(); })
        .def("count", [](const Model& s, int d) { return s.basis(d).count(); })
        .def("periodic", [](const Model& s, int d) { return s.basis(d).periodic(); })
        .def("knots", [](const Model& s, int d) { return s.basis(d).user_knots(); })
        .def("domain", [](const Model& s, int d) { return std::make_pair(s.basis(d).domain_start(), s.basis(d).domain_end()); })
        .def("spans", [](const Model& s, int d) {
            std::vector<std::pair<double, double>> out;
            const auto& ext = s.basis(d).extended();
            for (int sp : s.basis(d).spans()) out.emplace_back(ext[size_t(sp)], ext[size_t(sp + 1)]);
            return out;
        })
        .def("evaluate", [](const Model& s, const std::vector<double>& prm, int order) {
            require(order >= 0 && order <= 2, "evaluate: derivative order must be 0, 1 or 2");
            return s.evaluate(params_of(s, prm).data(), order);
        }, py::arg("params"), py::arg("order") = 0)
        .def("jacobian", [](const Model& s, const std::vector<double>& prm, int term) {
            return s.dense_jacobian(params_of(s, prm).data(), term);
        }, py::arg("params"), py::arg("term") = 0)
        .def("local_jacobian", [](const Model& s, const std::vector<double>& prm, int order) {
            LocalJacobian J;
            s.local_jacobian(params_of(s, prm).data(), order, J);
            return py::make_tuple(J.cp, J.R, J.Wc, Eigen::MatrixXd(J.s));
        }, py::arg("params"), py::arg("order") = 0,
           "(cp (nloc,), R (nloc, nterms), Wc (nloc, 3 nterms), s (nterms, 3)) of the local Jacobian");

    py::class_<Material>(m, "Material")
        .def(py::init(&make_material), py::arg("mass"), py::arg("damping"), py::arg("tension"), py::arg("rigidity"))
        .def_readwrite("mass", &Material::mu)
        .def_readwrite("damping", &Material::gamma)
        .def_property_readonly("tension", [](const Material& s) { return std::vector<double>(s.alpha.begin(), s.alpha.end()); })
        .def_property_readonly("rigidity", [](const Material& s) { return std::vector<double>(s.beta.begin(), s.beta.end()); });

    py::class_<Constraints>(m, "Constraints")
        .def(py::init<>())
        .def("add_label", &Constraints::add_label)
        .def("label", &Constraints::label)
        .def_readwrite("weights_fixed", &Constraints::weights_fixed)
        .def("add_rows", [](Constraints& c, const Eigen::VectorXi& row, const Eigen::VectorXi& col,
                            const Eigen::VectorXd& val, const Eigen::VectorXd& b, const Eigen::VectorXi& labels) {
            // COO rows of A p + b = 0: row/col/val (nnz,), b and labels (k,).
            require(row.size() == col.size() && col.size() == val.size(), "linear: row, col and value arrays differ in length");
            require(b.size() == labels.size(), "linear: b and labels differ in length");
            std::vector<LinearRow> rows(size_t(b.size()));
            for (Eigen::Index i = 0; i < b.size(); ++i) {
                rows[size_t(i)].b = b[i];
                rows[size_t(i)].label = labels[i];
            }
            for (Eigen::Index k = 0; k < row.size(); ++k) {
                require(row[k] >= 0 && row[k] < b.size(), "linear: row index out of range");
                rows[size_t(row[k])].entries.emplace_back(col[k], val[k]);
            }
            for (auto& r : rows) c.add_row(std::move(r));
        })
        .def("add_geometric", [](Constraints& c, const std::string& kind, int patch, const std::vector<double>& prm,
                                 const Eigen::Vector3d& vec, int label) {
            GeometricConstraint g;
            require(kind == "point" || kind == "normal", "constraint: kind must be 'point' or 'normal'");
            g.kind = kind == "point" ? GeometricConstraint::Point : GeometricConstraint::Normal;
            g.patch = patch;
            require(prm.size() <= 3, "constraint: too many parameters");
            for (size_t d = 0; d < prm.size(); ++d) {
                require(std::isfinite(prm[d]), "constraint: parameter is not finite");
                g.params[d] = prm[d];
            }
            require(vec.allFinite(), "constraint: target is not finite");
            g.vector = vec;
            g.label = label;
            c.add_geometric(g);
        })
        .def_property_readonly("row_count", [](const Constraints& c) { return c.rows().size(); })
        .def_property_readonly("geometric_count", [](const Constraints& c) { return c.geometric().size(); });

    m.def("reduce", [](const std::vector<Model>& models, const std::vector<Material>& mats, const Constraints& c,
                       bool frozen, bool least_squares) {
        std::vector<Patch> patches = make_patches(models, mats, {});
        Physics phys(patches, frozen);  // sets offsets
        Eigen::VectorXd p(phys.ndof());
        for (const Patch& pt : patches) p.segment(pt.offset, pt.model.ndof()) = pt.model.p();
        std::vector<GeometricConstraint> nonlinear;
        std::vector<LinearRow> rows = linear_rows(patches, c, p, frozen, nonlinear);
        Reduction r = c.reduce(phys.ndof(), rows, least_squares);
        py::dict d;
        d["G"] = r.G;
        d["q0"] = r.q0;
        d["free"] = r.free_dofs;
        d["redundant"] = r.redundant;
        d["residual"] = r.residual;
        std::vector<std::string> v;
        for (int lab : r.violated) v.push_back(c.label(lab));
        d["violated"] = v;
        d["nonlinear"] = nonlinear.size();
        return d;
    }, py::arg("models"), py::arg("materials"), py::arg("constraints"), py::arg("frozen"), py::arg("least_squares"));

    m.def("matrices", [](const std::vector<Model>& models, const std::vector<Material>& mats, bool frozen,
                         const std::vector<std::vector<int>>& nq) {
        std::vector<Patch> patches = make_patches(models, mats, nq);
        Physics phys(patches, frozen);
        Eigen::VectorXd p(phys.ndof());
        for (const Patch& pt : patches) p.segment(pt.offset, pt.model.ndof()) = pt.model.p();
        phys.update(p, Physics::Loads());
        return py::make_tuple(phys.assemble(1, 0, 0, false), phys.assemble(0, 1, 0, false), phys.assemble(0, 0, 1, false));
    }, py::arg("models"), py::arg("materials"), py::arg("frozen") = false, py::arg("quadrature") = std::vector<std::vector<int>>());

    py::class_<Simulation>(m, "Simulation")
        .def(py::init([](const std::vector<Model>& models, const std::vector<Material>& mats, const Constraints& c,
                         double dt, const std::string& scheme, bool frozen, bool least_squares,
                         const std::vector<std::vector<int>>& nq, int threads, double weight_min,
                         double weight_penalty, double weight_inertia, double matrix_tolerance) {
                 Settings s;
                 s.matrix_tolerance = matrix_tolerance;
                 s.weight_inertia = weight_inertia;
                 s.weight_min = weight_min;
                 s.weight_penalty = weight_penalty;
                 s.dt = dt;
                 s.scheme = parse_scheme(scheme);
                 s.frozen = frozen;
                 s.least_squares = least_squares;
                 s.threads = threads;
                 return std::make_unique<Simulation>(make_patches(models, mats, nq), c, s);
             }),
             py::arg("models"), py::arg("materials"), py::arg("constraints"), py::arg("dt"), py::arg("scheme"),
             py::arg("frozen"), py::arg("least_squares") = false, py::arg("quadrature") = std::vector<std::vector<int>>(),
             py::arg("threads") = 1, py::arg("weight_min") = 0.0, py::arg("weight_penalty") = 0.0, py::arg("weight_inertia") = 10.0,
             py::arg("matrix_tolerance") = 0.0)
        .def_property("p", [](const Simulation& s) { return s.p(); }, &Simulation::set_p)
        .def_property("velocity", &Simulation::velocity, &Simulation::set_velocity)
        .def("model", &Simulation::model)
        .def_property_readonly("patch_count", &Simulation::patch_count)
        .def_property("dt", [](const Simulation& s) { return s.settings().dt; }, &Simulation::set_dt)
        .def_property("threads", [](const Simulation& s) { return s.settings().threads; }, &Simulation::set_threads)
        .def_property("extrapolate", [](const Simulation& s) { return s.settings().extrapolate; }, &Simulation::set_extrapolate)
        .def("set_cg", &Simulation::set_cg, py::arg("max_iterations"), py::arg("tolerance"))
        .def_property_readonly("cg", [](const Simulation& s) { return py::make_tuple(s.settings().cg_max_iterations, s.settings().cg_tolerance); })
        .def("set_baumgarte", &Simulation::set_baumgarte, py::arg("a"), py::arg("b") = -1.0)
        .def("set_material", &Simulation::set_material)
        .def("material", [](const Simulation& s, int k) { return s.patches().at(size_t(k)).material; })
        .def_property_readonly("reduction", [](const Simulation& s) {
            const Reduction& r = s.reduction();
            py::dict d;
            d["G"] = r.G;
            d["q0"] = r.q0;
            d["free"] = r.free_dofs;
            d["redundant"] = r.redundant;
            d["residual"] = r.residual;
            d["nonlinear"] = s.nonlinear_count();
            return d;
        })
        .def("constraint_values", &Simulation::constraint_values)
        .def("add_spring", [](Simulation& s, int patch, const std::vector<double>& prm, const Eigen::Vector3d& target,
                              double k, double spread) {
            Spring sp;
            sp.patch = patch;
            require(prm.size() <= 3, "spring: too many parameters");
            for (size_t d = 0; d < prm.size(); ++d) sp.params[d] = prm[d];
            sp.target = target;
            sp.stiffness = k;
            sp.spread = spread;
            return s.add_spring(sp);
        })
        .def("move_spring", [](Simulation& s, int h, py::object target, py::object prm, py::object stiffness) {
            Eigen::Vector3d t;
            std::vector<double> pv(3, 0.0);
            const Eigen::Vector3d* tp = nullptr;
            const double* pp = nullptr;
            if (!target.is_none()) {
                t = target.cast<Eigen::Vector3d>();
                tp = &t;
            }
            if (!prm.is_none()) {
                auto v = prm.cast<std::vector<double>>();
                for (size_t d = 0; d < v.size() && d < 3; ++d) pv[d] = v[d];
                const Spring& old = s.spring(h);
                int dim = s.patches()[size_t(old.patch)].model.dim();
                require(int(v.size()) == dim, "spring: expected " + std::to_string(dim) + " parameters");
                pp = pv.data();
            }
            double k = 0.0;
            const double* kp = nullptr;
            if (!stiffness.is_none()) {
                k = stiffness.cast<double>();
                kp = &k;
            }
            s.move_spring(h, tp, pp, kp);
        }, py::arg("h"), py::arg("target"), py::arg("params"), py::arg("stiffness") = py::none())
        .def("remove_spring", &Simulation::remove_spring)
        .def("spring", [](const Simulation& s, int h) {
            const Spring& sp = s.spring(h);
            int dim = s.patches()[size_t(sp.patch)].model.dim();
            return py::make_tuple(sp.patch, std::vector<double>(sp.params, sp.params + dim), sp.target, sp.stiffness, sp.spread);
        })
        .def("add_spring_set", [](Simulation& s, int patch, const Eigen::MatrixXd& params, const Eigen::MatrixXd& targets,
                                  const Eigen::VectorXd& k) {
            SpringSet set;
            set.patch = patch;
            set.params = params;
            set.targets = targets;
            set.stiffness = k;
            return s.add_spring_set(set);
        }, "params (k, dim), targets (k, 3), stiffness (k,)")
        .def("update_spring_set", [](Simulation& s, int h, const Eigen::MatrixXd& params, const Eigen::MatrixXd& targets,
                                     const Eigen::VectorXd& k) {
            SpringSet set = s.spring_set(h);
            set.params = params;
            set.targets = targets;
            set.stiffness = k;
            s.update_spring_set(h, set);
        })
        .def("remove_spring_set", &Simulation::remove_spring_set)
        .def("set_generalized_force", &Simulation::set_generalized_force)
        .def("element_count", &Simulation::element_count)
        .def("element_box", &Simulation::element_box, "(2, dim): lower and upper corner of the element")
        .def("element_rule", &Simulation::element_rule, "(points (k, dim), weights (k,)) of the element's quadrature")
        .def("set_element_rule", &Simulation::set_element_rule)
        .def("set_element_density", &Simulation::set_element_density)
        .def("set_element_rules", &Simulation::set_element_rules)
        .def("set_force", &Simulation::set_force)
        .def("set_pressure", &Simulation::set_pressure)
        .def("step", [](Simulation& s, int n) {
            StepReport r;
            {
                py::gil_scoped_release release;
                r = s.step(n);
            }
            return step_dict(r);
        }, py::arg("n") = 1)
        .def("relax", [](Simulation& s, double tol, int max_steps) {
            RelaxReport r;
            {
                py::gil_scoped_release release;
                r = s.relax(tol, max_steps);
            }
            py::dict d;
            d["steps"] = r.steps;
            d["converged"] = r.converged;
            d["residual"] = r.residual;
            d["drift"] = r.drift;
            d["weights_stalled"] = r.weights_stalled;
            d["positions_residual"] = r.positions_residual;
            return d;
        }, py::arg("tol") = 1e-9, py::arg("max_steps") = 100000)
        .def("energy", [](const Simulation& s) {
            EnergyReport e = s.energy();
            py::dict d;
            d["kinetic"] = e.kinetic;
            d["potential"] = e.potential;
            d["springs"] = e.springs;
            d["weight_penalty"] = e.weight_penalty;
            d["weight_kinetic"] = e.weight_kinetic;
            d["total"] = e.kinetic + e.weight_kinetic + e.potential + e.springs + e.weight_penalty;
            return d;
        })
        .def("matrix", &Simulation::matrix);
}
