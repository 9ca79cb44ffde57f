// The social ellipse of an entity's role in front of a robot (SPEC section 7, SVR): the one test
// that the open-loop metrics, the harness metrics and the violation monitor share.
#pragma once

#include <limits>

#include "world/roles.h"

namespace sage {

// (lon, lat): an offset d expressed in a frame with heading (cos, sin) = (c, s); lon along the
// heading, lat to its left.
struct HeadingFrameOffset {
  double lon = 0.0;
  double lat = 0.0;
};

inline HeadingFrameOffset ToHeadingFrame(double dx, double dy, double c, double s) {
  return {c * dx + s * dy, -s * dx + c * dy};
}

// (lon / sigma_lon)^2 + (lat / sigma_lat)^2 for an entity ahead of the robot (lon >= 0); the
// entity is inside the ellipse when this is below 1. +infinity behind the robot and for roles
// without an ellipse (a sigma of 0).
inline double SocialEllipseLevel(const RoleTraits& traits, const HeadingFrameOffset& offset) {
  if (!(offset.lon >= 0.0) || !(traits.sigma_lon > 0.0) || !(traits.sigma_lat > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  const double a = offset.lon / traits.sigma_lon;
  const double b = offset.lat / traits.sigma_lat;
  return a * a + b * b;
}

inline bool InsideSocialEllipse(const RoleTraits& traits, const HeadingFrameOffset& offset) {
  return SocialEllipseLevel(traits, offset) < 1.0;
}

}  // namespace sage
