// The pair radius R_i within which an entity interacts with a robot (SPEC section 4): the
// harness's PIR and SVR count pairs inside it and the model perceives the entities inside it.
#pragma once

#include "world/roles.h"

namespace sage {

struct InteractionRadiusParams {
  double pha_radius = 3.6;      // m; Hall's social/public zone boundary
  double speed_horizon = 1.0;   // s of travel above walking speed added to the radius
  double walking_speed = 1.3;   // m/s
  double sensing_range = 10.0;  // m; the cap
  // SPEC fixes pedestrians (PHA) at pha_radius and scales only the other roles; the harness
  // metrics follow it. The shipped checkpoints were trained with pedestrians scaled by speed too
  // (false), so the model's perception keeps that until it is retrained.
  bool fixed_for_pha = true;
};

// pha_radius + max(0, r - r_PHA) + speed_horizon * max(0, speed - walking_speed), capped at the
// sensing range; r is the entity's circumscribed radius.
double InteractionRadius(const InteractionRadiusParams& params, Role role, double entity_radius,
                         double entity_speed);

}  // namespace sage
