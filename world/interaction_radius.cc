#include "world/interaction_radius.h"

#include <algorithm>

namespace sage {

double InteractionRadius(const InteractionRadiusParams& params, Role role, double entity_radius,
                         double entity_speed) {
  if (params.fixed_for_pha && role == Role::kPha) return params.pha_radius;
  const RoleTraits& pha = TraitsOf(Role::kPha);
  const double pha_radius = CircumscribedRadius(pha.length, pha.width);
  const double r = params.pha_radius + std::max(0.0, entity_radius - pha_radius) +
                   params.speed_horizon * std::max(0.0, entity_speed - params.walking_speed);
  return std::min(r, params.sensing_range);
}

}  // namespace sage
