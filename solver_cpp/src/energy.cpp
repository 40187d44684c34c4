// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/energy.hpp"

#include <omp.h>

namespace dnurbs {

FieldEnergy field_energy(const std::vector<Patch>& patches, const Eigen::VectorXd& p, const Eigen::VectorXd& v,
                         const Eigen::Vector3d& force, int threads) {
    FieldEnergy total;
    for (const Patch& patch : patches) {
        const Model& m = patch.model;
        const int D = m.dim();
        const int nt = deriv_table(D).count(2);
        const Eigen::VectorXd pk = p.segment(patch.offset, m.ndof());
        const bool kin = v.size() == p.size();
        const int ne = patch.elements.size();
        double T = 0, U = 0, W = 0;
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) reduction(+ : T, U, W)
        for (int e = 0; e < ne; ++e) {
            const Element& el = patch.elements.elements()[size_t(e)];
            LocalJacobian J;
            for (int q = 0; q < el.nqp(); ++q) {
                const double w = el.qw[q];
                if (w == 0.0) continue;
                m.local_jacobian(el.basis[size_t(q)], pk, 2, J);
                auto dens = [&](int kind) { return el.density.size() ? el.density(q, kind) : patch.material.value(D, kind); };
                for (int k = 1; k < nt; ++k) U += 0.5 * w * dens(k + 1) * J.s.row(k).squaredNorm();
                W += w * force.dot(J.s.row(0).transpose());
                if (kin) {
                    Eigen::Vector3d sdot = Eigen::Vector3d::Zero();
                    for (int i = 0; i < J.nloc(); ++i) {
                        const int g = patch.offset + 4 * J.cp[size_t(i)];
                        sdot += J.R(i, 0) * v.segment<3>(g) + v[g + 3] * J.Wc.block<1, 3>(i, 0).transpose();
                    }
                    T += 0.5 * w * dens(0) * sdot.squaredNorm();
                }
            }
        }
        total.kinetic += T;
        total.deformation += U;
        total.work += W;
    }
    return total;
}

}  // namespace dnurbs
