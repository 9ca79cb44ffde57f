// The deterministic Social Force planner baseline (paper appendix, Helbing and Molnar 1995):
// robots rolled forward under goal attraction and repulsion from entities, robots and walls.
#pragma once

#include <string>

#include "sage_core/planner.h"
#include "sage_core/planners/robot_stall.h"
#include "sage_core/sim/social_force.h"

namespace sage {

struct SocialForcePlannerOptions {
  // The robot row shapes the robots; other rows the entities. Default: the model's parameters
  // (with Helbing and Molnar's anticipating repulsion), robots feeling the interaction forces
  // unbounded: the baseline repels robots at full strength, where the generator's expert bounds
  // them for smooth ground truth.
  SocialForceParams forces = DefaultForces();
  double internal_dt = 0.1;   // integration step (s); kStepDt must be a multiple of it
  double cruise_speed = 1.0;  // desired speed = min(max(|v0|, cruise), v_max) (m/s)
  bool use_obstacles = true;  // repulsion from Observation::obstacles
  // The interaction forces a robot feels are rotated by this angle (rad, counter-clockwise):
  // exactly head-on encounters, where the social force is symmetric and stalls, resolve by
  // passing on the right.
  double pass_right_bias = 0.2;
  // The deadlock breaker: a robot that has stalled short of its goal (robot_stall.h) feels the
  // entities' social repulsion with its range B scaled by this factor (walls and robots
  // unchanged): as strong at contact, but short-ranged, so it edges into a passage that the aware
  // crowd then opens for it instead of waiting at the mouth. 1 disables it.
  StallTest stall;
  double stall_entity_range_scale = 0.3;

  static SocialForceParams DefaultForces();
};

// Entities move at the constant velocity of their last two valid history positions and exert
// forces but do not react; robots react to entities, to each other and to walls, heading for
// their local goals along their routes (stopping on the final goal), with speeds capped at the
// profile's v_max. The plan is the
// 0.4 s finite differences of the rolled-out robot positions. One sample.
class SocialForcePlanner : public Planner {
 public:
  explicit SocialForcePlanner(SocialForcePlannerOptions options = {});
  std::string Name() const override { return "social_force"; }
  PlanSet Plan(const Observation& observation, uint64_t seed) override;

 private:
  SocialForcePlannerOptions options_;
};

}  // namespace sage
