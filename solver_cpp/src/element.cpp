// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/element.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"
#include "dnurbs/material.hpp"
#include "dnurbs/quadrature.hpp"

namespace dnurbs {

ElementSet::ElementSet(const Model& model, std::array<int, 3> nq) {
    const int D = model.dim();
    for (int d = 0; d < D; ++d) {
        int n = nq[size_t(d)] > 0 ? nq[size_t(d)] : model.basis(d).degree() + 2;
        require(n >= 1 && n <= 64, "quadrature: points per direction must be 1..64");
        nq_[size_t(d)] = n;
    }
    const std::vector<int>* spans[3] = {nullptr, nullptr, nullptr};
    int count[3] = {1, 1, 1};
    for (int d = 0; d < D; ++d) {
        spans[d] = &model.basis(d).spans();
        count[d] = int(spans[d]->size());
    }
    for (int a = 0; a < count[0]; ++a)
        for (int b = 0; b < count[1]; ++b)
            for (int c = 0; c < count[2]; ++c) {
                Element el;
                int idx[3] = {a, b, c};
                int nqp = 1;
                for (int d = 0; d < D; ++d) {
                    const auto& ext = model.basis(d).extended();
                    int s = (*spans[d])[size_t(idx[d])];
                    el.span[d] = s;
                    el.lo[d] = ext[size_t(s)];
                    el.hi[d] = ext[size_t(s + 1)];
                    nqp *= nq_[size_t(d)];
                }
                el.qp.resize(nqp, D);
                el.qw.resize(nqp);
                for (int q = 0; q < nqp; ++q) {
                    int rem = q;
                    double w = 1.0;
                    for (int d = D - 1; d >= 0; --d) {
                        const GaussRule& g = gauss_legendre(nq_[size_t(d)]);
                        int k = rem % nq_[size_t(d)];
                        rem /= nq_[size_t(d)];
                        double h = el.hi[d] - el.lo[d];
                        el.qp(q, d) = el.lo[d] + h * g.x[size_t(k)];
                        w *= h * g.w[size_t(k)];
                    }
                    el.qw[q] = w;
                }
                fill_basis(model, el);
                elements_.push_back(std::move(el));
            }
}

void ElementSet::fill_basis(const Model& model, Element& el) {
    const int D = model.dim();
    el.basis.resize(size_t(el.nqp()));
    for (int q = 0; q < el.nqp(); ++q) {
        PointBasis& b = el.basis[size_t(q)];
        for (int d = 0; d < D; ++d) {
            const KnotVector& kv = model.basis(d);
            const int p = kv.degree();
            b.span[d] = el.span[d];
            Eigen::MatrixXd ders(3, p + 1);
            ders.setZero();
            kv.evaluate(el.span[d], el.qp(q, d), std::min(2, p), ders.topRows(std::min(2, p) + 1));
            b.ders[d].setZero();
            b.ders[d].leftCols(p + 1) = ders;
        }
    }
    // The element's control points equal those of any of its points.
    LocalJacobian J;
    PointBasis b0;
    for (int d = 0; d < D; ++d) b0.span[d] = el.span[d];
    for (int d = 0; d < D; ++d) b0.ders[d].setOnes();
    model.local_jacobian(b0, model.p(), 0, J);
    el.cp = J.cp;
}

void ElementSet::set_rule(const Model& model, int e, const Eigen::MatrixXd& points,
                          const Eigen::VectorXd& weights) {
    require(e >= 0 && e < size(), "quadrature: element index out of range");
    Element& el = elements_[size_t(e)];
    const int D = model.dim();
    require(points.cols() == D && points.rows() == weights.size(),
            "quadrature: points must be (k, dim) and weights (k)");
    for (int q = 0; q < points.rows(); ++q) {
        require(std::isfinite(weights[q]) && weights[q] >= 0, "quadrature: weights must be finite and >= 0");
        for (int d = 0; d < D; ++d) {
            double x = points(q, d);
            double tol = 1e-12 * std::max(1.0, std::abs(el.hi[d] - el.lo[d]));
            require(std::isfinite(x) && x >= el.lo[d] - tol && x <= el.hi[d] + tol,
                    "quadrature: point " + std::to_string(q) + " lies outside element " + std::to_string(e));
        }
    }
    el.qp = points;
    el.qw = weights;
    el.density.resize(0, 0);
    fill_basis(model, el);
    standard_ = false;
}

void ElementSet::set_density(int e, const Eigen::MatrixXd& samples, int dim) {
    require(e >= 0 && e < size(), "density: element index out of range");
    Element& el = elements_[size_t(e)];
    require(samples.rows() == el.nqp() && samples.cols() == density_kinds(dim),
            "density: samples must be (nqp, " + std::to_string(density_kinds(dim)) + ") for element " +
                std::to_string(e));
    require(samples.allFinite() && (samples.array() >= 0).all(), "density: samples must be finite and >= 0");
    el.density = samples;
    standard_ = false;
}

void ElementSet::apply_mask(const std::vector<Eigen::VectorXd>& mask) {
    require(int(mask.size()) == size(), "mask: one row per element expected");
    for (int e = 0; e < size(); ++e) {
        require(mask[size_t(e)].size() == elements_[size_t(e)].nqp(), "mask: one value per quadrature point");
        elements_[size_t(e)].qw.array() *= mask[size_t(e)].array();
    }
    standard_ = false;
}

}  // namespace dnurbs
