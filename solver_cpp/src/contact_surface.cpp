// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/contact_surface.hpp"

#include <utility>

#include "dnurbs/errors.hpp"

namespace dnurbs {

OrientedBSpline::OrientedBSpline(BSplineSurface surface, double sign) : s_(std::move(surface)), sign_(sign) {
    require(sign == 1.0 || sign == -1.0, "oriented bspline surface: sign must be +1 or -1");
}

bool OrientedBSpline::frame(double u, double v, OrientedFrame& out) const {
    SurfaceDerivatives d;
    s_.evaluate(u, v, 2, d);
    return oriented_frame(d, sign_, out);
}

bool OrientedBSpline::offset_frame(double u, double v, double offset, OffsetFrame& out) const {
    if (!frame(u, v, out.f)) return false;
    fill_offset(offset, out);
    return true;
}

}  // namespace dnurbs
