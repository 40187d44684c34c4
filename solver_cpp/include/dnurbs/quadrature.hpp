// SPDX-License-Identifier: GPL-3.0-or-later
// Gauss–Legendre rules on [0, 1] (§6.2 integrates element matrices with them).
#pragma once
#include <vector>

namespace dnurbs {

struct GaussRule {
    std::vector<double> x;  // abscissas in (0, 1)
    std::vector<double> w;  // weights, summing to 1
};

// n-point rule, 1 <= n <= 64; exact for polynomials of degree 2n - 1.
const GaussRule& gauss_legendre(int n);

}  // namespace dnurbs
