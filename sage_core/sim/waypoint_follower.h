// Walks an entity through the waypoints of its SocialForceBehaviour: which waypoint is the
// current goal, when to switch to the next, and whether it is the final stop.
#pragma once

#include <Eigen/Core>

#include "sage_core/sim/social_force.h"
#include "world/scenario.h"

namespace sage {

// Switch radius of a role at a desired speed: max(0.75 m, v0 tau / 2), so that slow walkers
// touch their waypoints while riders and vehicles (long relaxation) start turning early
// enough not to overshoot the next leg.
double WaypointSwitchRadius(const SocialForceParams& params, Role role, double desired_speed);

// The desired speed an entity walks at: the behaviour's, or the role's nominal speed for 0.
double BehaviourSpeed(const SocialForceBehaviour& behaviour, Role role);

class WaypointFollower {
 public:
  WaypointFollower(const SocialForceBehaviour& behaviour, double switch_radius);

  // Advances past every waypoint within the switch radius of `position` (the last one of a
  // non-looping behaviour is never passed) and writes goal, desired speed and stop_at_goal into
  // the agent: standing at its start until start_time, then heading for the current waypoint.
  void Update(double time, double desired_speed, SocialForceAgent& agent);

  int current() const { return current_; }

 private:
  const SocialForceBehaviour* behaviour_;
  double switch_radius_;
  int current_ = 0;
};

}  // namespace sage
