// SPDX-License-Identifier: GPL-3.0-or-later
// The linear constraint rows a simulation reduces (eq. 21): the user's rows,
// the frozen weights, and point/normal constraints while weights are frozen;
// the other geometric constraints are returned as nonlinear.
#pragma once
#include <vector>

#include "dnurbs/constraints.hpp"

namespace dnurbs {

std::vector<LinearRow> linear_rows(const std::vector<Patch>& patches, const Constraints& c, const Eigen::VectorXd& p,
                                   bool frozen, std::vector<GeometricConstraint>& nonlinear);

}  // namespace dnurbs
