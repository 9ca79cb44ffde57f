#include "sage_core/sim/waypoint_follower.h"

#include <algorithm>

namespace sage {

double WaypointSwitchRadius(const SocialForceParams& params, Role role, double desired_speed) {
  return std::max(0.75, 0.5 * desired_speed * params.role[RoleId(role)].relaxation_time);
}

double BehaviourSpeed(const SocialForceBehaviour& behaviour, Role role) {
  return behaviour.desired_speed > 0.0 ? behaviour.desired_speed : TraitsOf(role).nominal_speed;
}

WaypointFollower::WaypointFollower(const SocialForceBehaviour& behaviour, double switch_radius)
    : behaviour_(&behaviour), switch_radius_(switch_radius) {}

void WaypointFollower::Update(double time, double desired_speed, SocialForceAgent& agent) {
  const auto& waypoints = behaviour_->waypoints;
  const int n = static_cast<int>(waypoints.size());
  if (n == 0 || time < behaviour_->start_time) {
    // Waiting (or nowhere to go): hold the start (or the current spot) and brake.
    agent.goal = n == 0 ? agent.position : behaviour_->start;
    agent.desired_speed = 0.0;
    agent.stop_at_goal = true;
    return;
  }
  // At most n switches per update, so that a loop of coincident waypoints cannot spin forever.
  for (int k = 0; k < n; ++k) {
    const bool last = current_ == n - 1;
    if (last && !behaviour_->loop) break;
    if ((waypoints[current_] - agent.position).norm() > switch_radius_) break;
    current_ = last ? 0 : current_ + 1;
  }
  agent.goal = waypoints[current_];
  agent.desired_speed = desired_speed;
  agent.stop_at_goal = !behaviour_->loop && current_ == n - 1;
}

}  // namespace sage
