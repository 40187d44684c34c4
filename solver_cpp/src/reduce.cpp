// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/reduce.hpp"

namespace dnurbs {

std::vector<LinearRow> linear_rows(const std::vector<Patch>& patches, const Constraints& c, const Eigen::VectorXd& p,
                                   bool frozen, std::vector<GeometricConstraint>& nonlinear) {
    std::vector<LinearRow> rows = c.rows();
    nonlinear.clear();
    const bool weights_held = frozen || c.weights_fixed;
    if (weights_held) {
        for (Eigen::Index i = 3; i < p.size(); i += 4) {
            LinearRow r;
            r.entries.emplace_back(int(i), 1.0);
            r.b = -p[i];
            r.label = -1;
            rows.push_back(std::move(r));
        }
    }
    for (const GeometricConstraint& g : c.geometric()) {
        if (!weights_held) {
            nonlinear.push_back(g);
            continue;
        }
        for (LinearRow& r : Constraints::frozen_rows(patches, p, g)) rows.push_back(std::move(r));
    }
    return rows;
}

}  // namespace dnurbs
