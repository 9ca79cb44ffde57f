// The heading of a planar velocity, as SPEC section 3 defines it for plans, metrics and
// energies alike: theta = atan2(v_y, v_x + eps), so a standing agent faces +x.
#pragma once

namespace sage {

// The eps of theta = atan2(v_y, v_x + eps): keeps the heading of a zero velocity defined.
inline constexpr double kHeadingEpsilon = 1e-6;

}  // namespace sage
