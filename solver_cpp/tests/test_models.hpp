// SPDX-License-Identifier: GPL-3.0-or-later
// Small models shared by the unit tests.
#pragma once
#include <random>

#include "dnurbs/model.hpp"

namespace dnurbs::test {

inline std::vector<double> open_knots(int n, int p) {
    std::vector<double> k(size_t(n + p + 1));
    for (int i = 0; i <= p; ++i) k[size_t(i)] = 0.0, k[size_t(n + i)] = 1.0;
    for (int i = p + 1; i < n; ++i) k[size_t(i)] = double(i - p) / (n - p);
    return k;
}

inline std::vector<double> periodic_knots(int n) {
    std::vector<double> k(size_t(n + 1));
    for (int i = 0; i <= n; ++i) k[size_t(i)] = double(i) / n;
    return k;
}

// A wavy surface with positive weights (separable or not).
inline Model surface(int nu, int nv, int pu, int pv, bool periodic_u, bool separable_weights) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(0.6, 1.6);
    std::vector<double> a(static_cast<size_t>(nu)), b(static_cast<size_t>(nv));
    for (auto& x : a) x = U(rng);
    for (auto& x : b) x = U(rng);
    Eigen::VectorXd p(4 * nu * nv);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const int g = i * nv + j;
            double t = double(i) / nu;
            p.segment<3>(4 * g) << (periodic_u ? std::cos(2 * M_PI * t) * (2 + 0.1 * j) : i), j,
                0.3 * std::sin(1.0 * i + 0.5 * j) + (periodic_u ? std::sin(2 * M_PI * t) : 0.0);
            p[4 * g + 3] = separable_weights ? a[size_t(i)] * b[size_t(j)] : U(rng);
        }
    std::vector<KnotVector> bases;
    bases.emplace_back(periodic_u ? periodic_knots(nu) : open_knots(nu, pu), pu, nu, periodic_u);
    bases.emplace_back(open_knots(nv, pv), pv, nv, false);
    return Model(bases, p);
}

}  // namespace dnurbs::test
