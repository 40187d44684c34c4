// SPDX-License-Identifier: GPL-3.0-or-later
// Damped Newton's method for small square systems (the rolling-ball contacts),
// step for step the rules of geometry/newton.py so that the C++ and Python
// paths stop at the same iterate and fail for the same reasons:
//   full steps, halved until the residual norm decreases or lam < 1e-3 (then
//   the last trial is taken anyway); an evaluation that fails counts as an
//   infinite residual; a non-finite trial residual ends the iteration ("left");
//   an exactly singular Jacobian ends it ("singular"); max_iter steps without
//   |residual| <= tol end it ("stalled").
// Nothing here throws: the outcome is a status.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace dnurbs {

enum class NewtonStatus { Converged, Singular, Left, Stalled, Degenerate };

template <int N>
struct NewtonResult {
    NewtonStatus status = NewtonStatus::Degenerate;
    Eigen::Matrix<double, N, 1> x;
    double residual = std::numeric_limits<double>::infinity();  // |residual| at x
    int iterations = 0;
};

// Solves a x = b by Gaussian elimination with partial pivoting (LAPACK's
// dgesv, which numpy.linalg.solve calls): false only for an exactly zero
// pivot, the one case in which numpy raises LinAlgError.
template <int N>
bool solve_small(Eigen::Matrix<double, N, N> a, Eigen::Matrix<double, N, 1>& b) {
    for (int k = 0; k < N; ++k) {
        int p = k;
        for (int i = k + 1; i < N; ++i)
            if (std::abs(a(i, k)) > std::abs(a(p, k))) p = i;
        if (a(p, k) == 0.0) return false;
        if (p != k) {
            a.row(p).swap(a.row(k));
            std::swap(b(p), b(k));
        }
        for (int i = k + 1; i < N; ++i) {
            const double f = a(i, k) / a(k, k);
            a.row(i).tail(N - k - 1) -= f * a.row(k).tail(N - k - 1);
            b(i) -= f * b(k);
        }
    }
    for (int k = N - 1; k >= 0; --k) {
        double s = b(k);
        for (int j = k + 1; j < N; ++j) s -= a(k, j) * b(j);
        b(k) = s / a(k, k);
    }
    return true;
}

// system(x, residual, jacobian) -> bool: false where it cannot be evaluated
// (a degenerate surface point).  Degenerate: it cannot be evaluated at x0.
template <int N, class System>
NewtonResult<N> damped_newton(System&& system, const Eigen::Matrix<double, N, 1>& x0, double tol, int max_iter) {
    using Vec = Eigen::Matrix<double, N, 1>;
    using Mat = Eigen::Matrix<double, N, N>;
    NewtonResult<N> out;
    out.x = x0;
    Vec residual, r_t;
    Mat jac, j_t;
    if (!system(out.x, residual, jac)) return out;
    double size = residual.norm();
    for (int it = 0; it < max_iter; ++it) {
        out.iterations = it;
        out.residual = size;
        if (size <= tol) {
            out.status = NewtonStatus::Converged;
            return out;
        }
        Vec step = -residual;
        if (!solve_small<N>(jac, step)) {
            out.status = NewtonStatus::Singular;
            return out;
        }
        double lam = 1.0, n_t;
        Vec trial;
        while (true) {
            trial = out.x + lam * step;
            n_t = system(trial, r_t, j_t) ? r_t.norm() : std::numeric_limits<double>::infinity();
            if (n_t < size || lam < 1e-3) break;
            lam *= 0.5;
        }
        if (!std::isfinite(n_t)) {
            out.status = NewtonStatus::Left;
            return out;
        }
        out.x = trial;
        residual = r_t;
        jac = j_t;
        size = n_t;
    }
    out.iterations = max_iter;
    out.residual = size;
    out.status = NewtonStatus::Stalled;
    return out;
}

}  // namespace dnurbs
