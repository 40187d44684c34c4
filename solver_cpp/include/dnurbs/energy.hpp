// SPDX-License-Identifier: GPL-3.0-or-later
// Energies by direct quadrature of the fields (no matrices): the kinetic
// energy T = ½ ∫ μ |J ṗ|² (eq. 11), the deformation energy U of eq. (15)
// and the work ∫ f·s of a constant force density.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "dnurbs/physics.hpp"

namespace dnurbs {

struct FieldEnergy {
    double kinetic = 0, deformation = 0, work = 0;
};

// p, v: global coordinates and velocities (v may be empty: no kinetic term).
FieldEnergy field_energy(const std::vector<Patch>& patches, const Eigen::VectorXd& p, const Eigen::VectorXd& v,
                         const Eigen::Vector3d& force, int threads);

}  // namespace dnurbs
