// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/material.hpp"

#include <cmath>

#include "dnurbs/errors.hpp"

namespace dnurbs {

void Material::validate(int dim) const {
    const char* names[] = {"mass", "damping"};
    for (int k = 0; k < density_kinds(dim); ++k) {
        double v = value(dim, k);
        std::string name = k < 2 ? names[k] : (k < 2 + dim ? "tension" : "rigidity");
        require(std::isfinite(v), "material: " + name + " is not finite");
        require(v >= 0, "material: " + name + " must not be negative (got " + std::to_string(v) + ")");
    }
}

}  // namespace dnurbs
