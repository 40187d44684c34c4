// SPDX-License-Identifier: GPL-3.0-or-later
// The one layout in which every surface evaluator hands its derivatives to Python.
// Shape at this boundary: (6, 3) float, rows S, S_u, S_v, S_uu, S_uv, S_vv.
#pragma once

#include <Eigen/Core>

#include "dnurbs/analytic_surface.hpp"

namespace dnurbs_bindings {

using Rows6 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

inline Rows6 derivative_rows(const dnurbs::SurfaceDerivatives& d) {
    Rows6 out;
    out << d.s.transpose(), d.su.transpose(), d.sv.transpose(), d.suu.transpose(), d.suv.transpose(),
        d.svv.transpose();
    return out;
}

}  // namespace dnurbs_bindings
