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
    bool indefinite = false;  // stopped on a direction of non-positive curvature
};

// r = b - A x (no product for a zero start) and r0 = ||r||; false when
// there is nothing to iterate (r0 below abs_floor, or not finite).
template <class Apply>
bool start_residual(Apply&& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x, double abs_floor,
                    Eigen::VectorXd& r, double& r0, CGReport& rep) {
    r = b;
    if (!x.isZero(0.0)) {
        Eigen::VectorXd Ax(b.size());
        A(x, Ax);
        r -= Ax;
    }
    r0 = r.norm();
    if (r0 <= abs_floor || !std::isfinite(r0)) {
        rep.residual = std::isfinite(r0) ? 0.0 : r0;
        return false;
    }
    return true;
}

// precond(r, z): z = P⁻¹ r for a symmetric positive definite P.
template <class Apply, class Precond>
CGReport preconditioned_cg(Apply&& A, const Eigen::VectorXd& b, Precond&& precond, Eigen::VectorXd& x,
                           int max_iter, double tol, double abs_floor = 0.0) {
    CGReport rep;
    Eigen::VectorXd r;
    double r0 = 0.0;
    if (!start_residual(A, b, x, abs_floor, r, r0, rep)) return rep;
    Eigen::VectorXd z(b.size());
    precond(r, z);
    Eigen::VectorXd d = z, Ad(b.size());
    double rz = r.dot(z);
    double rn = r0;
    while (rep.iterations < max_iter && rn > tol * r0 && rn > abs_floor) {
        A(d, Ad);
        const double dAd = d.dot(Ad);
        if (!(dAd > 0)) break;  // semi-definite direction: nothing more to gain
        const double alpha = rz / dAd;
        x += alpha * d;
        r -= alpha * Ad;
        ++rep.iterations;
        rn = r.norm();
        precond(r, z);
        const double rz_new = r.dot(z);
        d = z + (rz_new / rz) * d;
        rz = rz_new;
    }
    rep.residual = rn <= abs_floor ? 0.0 : rn / r0;
    rep.indefinite = rep.iterations < max_iter && rn > tol * r0 && rn > abs_floor;
    return rep;
}

// The same iteration with z = inv_d .* r, its vector updates fused into one
// pass (x, r, z and both reductions) and one for the direction: on large
// frozen nets the separate passes cost as much as a third of the products.
template <class Apply>
CGReport jacobi_cg(Apply&& A, const Eigen::VectorXd& b, const Eigen::VectorXd& inv_d, Eigen::VectorXd& x,
                   int max_iter, double tol, double abs_floor = 0.0) {
    CGReport rep;
    const Eigen::Index n = b.size();
    Eigen::VectorXd r;
    double r0 = 0.0;
    if (!start_residual(A, b, x, abs_floor, r, r0, rep)) return rep;
    Eigen::VectorXd z = inv_d.cwiseProduct(r);
    Eigen::VectorXd d = z, Ad(n);
    double rz = r.dot(z);
    double rn = r0;
    double* xp = x.data();
    double* rp = r.data();
    double* zp = z.data();
    double* dp = d.data();
    const double* ip = inv_d.data();
    while (rep.iterations < max_iter && rn > tol * r0 && rn > abs_floor) {
        A(d, Ad);
        const double dAd = d.dot(Ad);
        if (!(dAd > 0)) break;
        const double alpha = rz / dAd;
        const double* ap = Ad.data();
        // Eight partial sums per reduction: lanes of a vector, not one
        // chain of dependent additions.
        constexpr int kLanes = 8;
        double rr_l[kLanes] = {}, rz_l[kLanes] = {};
        const Eigen::Index n8 = n - n % kLanes;
        for (Eigen::Index i0 = 0; i0 < n8; i0 += kLanes)
            for (int l = 0; l < kLanes; ++l) {
                const Eigen::Index i = i0 + l;
                xp[i] += alpha * dp[i];
                const double ri = rp[i] - alpha * ap[i];
                rp[i] = ri;
                zp[i] = ip[i] * ri;
                rr_l[l] += ri * ri;
                rz_l[l] += ri * zp[i];
            }
        for (Eigen::Index i = n8; i < n; ++i) {
            xp[i] += alpha * dp[i];
            rp[i] -= alpha * ap[i];
            zp[i] = ip[i] * rp[i];
            rr_l[0] += rp[i] * rp[i];
            rz_l[0] += rp[i] * zp[i];
        }
        double rr = 0.0, rz_new = 0.0;
        for (int l = 0; l < kLanes; ++l) rr += rr_l[l], rz_new += rz_l[l];
        ++rep.iterations;
        rn = std::sqrt(rr);
        const double beta = rz_new / rz;
        for (Eigen::Index i = 0; i < n; ++i) dp[i] = zp[i] + beta * dp[i];
        rz = rz_new;
    }
    rep.residual = rn <= abs_floor ? 0.0 : rn / r0;
    rep.indefinite = rep.iterations < max_iter && rn > tol * r0 && rn > abs_floor;
    return rep;
}

// Jacobi-preconditioned conjugate gradients.
template <class Apply>
CGReport conjugate_gradients(Apply&& A, const Eigen::VectorXd& b, const Eigen::VectorXd& diag, Eigen::VectorXd& x,
                             int max_iter, double tol, double abs_floor = 0.0) {
    const Eigen::VectorXd inv = diag.cwiseAbs().cwiseMax(1e-300).cwiseInverse();
    return preconditioned_cg(A, b, [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { z = inv.cwiseProduct(r); },
                             x, max_iter, tol, abs_floor);
}

}  // namespace dnurbs
