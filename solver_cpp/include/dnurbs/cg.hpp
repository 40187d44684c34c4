// SPDX-License-Identifier: GPL-3.0-or-later
// Jacobi-preconditioned conjugate gradients (§6.3: at most 10 iterations per
// step, residual 1e-3, as in the paper). The residual is measured relative to
// the initial one of the warm-started system, so an iteration that stands
// still has met the equations exactly.
#pragma once
#include <Eigen/Dense>
#include <cmath>

namespace dnurbs {

struct CGReport {
    int iterations = 0;
    double residual = 0.0;  // ||r|| / ||r0|| (0 if r0 = 0)
};

template <class Apply>
CGReport conjugate_gradients(Apply&& A, const Eigen::VectorXd& b, const Eigen::VectorXd& diag, Eigen::VectorXd& x,
                             int max_iter, double tol) {
    CGReport rep;
    Eigen::VectorXd Ax(b.size());
    A(x, Ax);
    Eigen::VectorXd r = b - Ax;
    const double r0 = r.norm();
    if (r0 == 0.0 || !std::isfinite(r0)) {
        rep.residual = std::isfinite(r0) ? 0.0 : r0;
        return rep;
    }
    Eigen::VectorXd inv = diag.cwiseAbs().cwiseMax(1e-300).cwiseInverse();
    Eigen::VectorXd z = inv.cwiseProduct(r), d = z, Ad(b.size());
    double rz = r.dot(z);
    double rn = r0;
    while (rep.iterations < max_iter && rn > tol * r0) {
        A(d, Ad);
        const double dAd = d.dot(Ad);
        if (!(dAd > 0)) break;  // semi-definite direction: nothing more to gain
        const double alpha = rz / dAd;
        x += alpha * d;
        r -= alpha * Ad;
        ++rep.iterations;
        rn = r.norm();
        z = inv.cwiseProduct(r);
        const double rz_new = r.dot(z);
        d = z + (rz_new / rz) * d;
        rz = rz_new;
    }
    rep.residual = rn / r0;
    return rep;
}

}  // namespace dnurbs
