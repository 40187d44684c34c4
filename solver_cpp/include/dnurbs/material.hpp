// SPDX-License-Identifier: GPL-3.0-or-later
// Physical densities of a D-NURBS (§4.3): mass μ, damping γ, tension α and
// rigidity β of the thin-plate-under-tension energy (eq. 15), generalized to
// 1 and 3 parameters. Uniform values here; per-quadrature-point samples live
// in the elements (element.hpp).
#pragma once
#include <array>
#include <string>

namespace dnurbs {

// Density kinds in sample arrays: 0 μ, 1 γ, 2.. tension per parameter,
// then rigidity per second-derivative term (uu, uv, uw, vv, vw, ww order
// restricted to the model's parameters: β11, β12, β22 for surfaces).
inline int density_kinds(int dim) { return 2 + dim + dim * (dim + 1) / 2; }

struct Material {
    double mu = 1.0;      // mass density μ (eq. 12)
    double gamma = 1.0;   // damping density γ (eq. 14)
    std::array<double, 3> alpha{{1.0, 1.0, 1.0}};            // tension α_ii
    std::array<double, 6> beta{{1.0, 1.0, 1.0, 1.0, 1.0, 1.0}};  // rigidity β_ij

    // Uniform value of density kind k for a model with `dim` parameters.
    double value(int dim, int k) const {
        if (k == 0) return mu;
        if (k == 1) return gamma;
        if (k < 2 + dim) return alpha[size_t(k - 2)];
        return beta[size_t(k - 2 - dim)];
    }
    void validate(int dim) const;  // throws InvalidArgument naming the density
};

}  // namespace dnurbs
