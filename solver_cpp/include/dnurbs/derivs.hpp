// SPDX-License-Identifier: GPL-3.0-or-later
// Parametric derivative multi-indices up to order 2 for 1, 2 and 3 parameters.
// Term 0 is the value; then first derivatives; then second derivatives in the
// order (uu, uv, uw, vv, vw, ww) restricted to the model's parameters — the
// order of the rigidity densities (β11, β12, β22 for surfaces, eq. 15).
#pragma once
#include <array>
#include <cstddef>
#include <vector>

namespace dnurbs {

using MultiIndex = std::array<int, 3>;

struct DerivTable {
    int dim = 0;
    std::vector<MultiIndex> terms;  // terms[k] = derivative orders per parameter
    int count(int max_order) const {  // terms of order <= max_order
        int n = 0;
        for (const auto& t : terms)
            if (t[0] + t[1] + t[2] <= max_order) ++n;
        return n;
    }
    int index_of(const MultiIndex& m) const {
        for (std::size_t k = 0; k < terms.size(); ++k)
            if (terms[k] == m) return int(k);
        return -1;
    }
    // Leibniz pairs: for each term k, the sub-terms j < k (componentwise <=,
    // j != k) with binomial coefficient and the index of terms[k] - terms[j].
    struct Pair { int sub, rest; double coeff; };
    std::vector<std::vector<Pair>> leibniz;
};

const DerivTable& deriv_table(int dim);

inline int first_order_count(int dim) { return dim; }
inline int second_order_count(int dim) { return dim * (dim + 1) / 2; }

}  // namespace dnurbs
