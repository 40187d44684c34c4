// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/derivs.hpp"

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

double binom(int n, int k) { return (k == 0 || k == n) ? 1.0 : (n == 2 && k == 1 ? 2.0 : 1.0); }

DerivTable build(int dim) {
    DerivTable t;
    t.dim = dim;
    t.terms.push_back({0, 0, 0});
    for (int d = 0; d < dim; ++d) {
        MultiIndex m{0, 0, 0};
        m[size_t(d)] = 1;
        t.terms.push_back(m);
    }
    for (int a = 0; a < dim; ++a)
        for (int b = a; b < dim; ++b) {
            MultiIndex m{0, 0, 0};
            m[size_t(a)] += 1;
            m[size_t(b)] += 1;
            t.terms.push_back(m);
        }
    t.leibniz.resize(t.terms.size());
    for (size_t k = 0; k < t.terms.size(); ++k)
        for (size_t j = 0; j < k; ++j) {
            const auto& K = t.terms[k];
            const auto& J = t.terms[j];
            if (J[0] > K[0] || J[1] > K[1] || J[2] > K[2]) continue;
            MultiIndex rest{K[0] - J[0], K[1] - J[1], K[2] - J[2]};
            double c = binom(K[0], J[0]) * binom(K[1], J[1]) * binom(K[2], J[2]);
            t.leibniz[k].push_back({int(j), t.index_of(rest), c});
        }
    return t;
}

}  // namespace

const DerivTable& deriv_table(int dim) {
    static const DerivTable t1 = build(1), t2 = build(2), t3 = build(3);
    require(dim >= 1 && dim <= 3, "model: parametric dimension must be 1, 2 or 3");
    return dim == 1 ? t1 : dim == 2 ? t2 : t3;
}

}  // namespace dnurbs
