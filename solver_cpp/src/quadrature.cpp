// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/quadrature.hpp"

#include <cmath>
#include <map>
#include <mutex>

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

// Newton iteration on the Legendre polynomial from Chebyshev-like guesses;
// converges to machine precision in a few steps for n <= 64.
GaussRule compute_rule(int n) {
    GaussRule r;
    r.x.resize(size_t(n));
    r.w.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
        double z = std::cos(M_PI * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = 0.0;
            for (int k = 1; k <= n; ++k) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1.0);
            double dz = p0 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        // Map from [-1, 1] to [0, 1].
        r.x[size_t(n - 1 - i)] = 0.5 * (z + 1.0);
        r.w[size_t(n - 1 - i)] = 1.0 / ((1.0 - z * z) * dp * dp);
    }
    return r;
}

}  // namespace

const GaussRule& gauss_legendre(int n) {
    require(n >= 1 && n <= 64, "quadrature: points per direction must be between 1 and 64, got " +
                                   std::to_string(n));
    static std::mutex mutex;
    static std::map<int, GaussRule> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, compute_rule(n)).first;
    return it->second;
}

}  // namespace dnurbs
