// The deterministic Social Force planner baseline (paper appendix, Helbing and Molnar 1995):
// robots rolled forward under goal attraction and repulsion from entities, robots and walls.
#pragma once

#include <string>

#include "sage_core/planner.h"
#include "sage_core/planners/one_lane_passage.h"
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
  // Turns in one-lane passages (a door, a gap): a robot whose course enters one gives way, short
  // of its mouth, to a robot of the team coming the other way with the right of way
  // (one_lane_passage.h). Without it two robots met face to face in the doorway example's 1.2 m
  // door and held each other there until their limits. width 0 disables it.
  OneLanePassageRule passage;
  // Robot-robot deadlock (two robots face to face in a door too narrow for both, where the
  // forces balance): a stalled robot within yield_range of a stalled robot of lower index, the
  // two heading for goals on each other's side with a passage narrower than
  // yield_passage_width between them (the narrowest free chord on the line joining them, from
  // the observation's obstacles), yields for this plan, backing yield_distance away from it
  // instead of heading for its goal, so the other passes. The team planner may order its own
  // robots; entities are never asked to yield. yield_range 0 disables it, the default: 2 solves
  // the doorway example (two robots meeting in its 1.2 m door), but on the embodied suite at
  // N_r = 3 (controlled / SocialGym-style, seeds 0-15) success is 0.88 / 0.75 without yielding,
  // 0.81 / 0.71 yielding in passages and 0.79 / 0.65 anywhere (yield_passage_width 0): three
  // robots and a crowd in the bottleneck's gap back off into each other (docs/EMBODIED.md). The
  // turns above decide before either robot enters, and take N_r = 3 to 0.83.
  double yield_range = 0.0;     // m between the robots' centres
  double yield_distance = 2.0;  // m backed off
  // m: two robots (circles of 0.78 m) with their margins pass in 2 m (the bottleneck's gap is 1.6
  // m, the hallway 3 m, the corridor and the intersection's roads 4 m)
  double yield_passage_width = 2.0;
  double yield_speed = 0.5;  // m/s while backing off
  // Headway: in the roll-out a robot that has not stalled closes on an entity ahead of it (one
  // not walking towards it) no faster than it could still stop short of it if the entity stopped
  // dead, after a reaction time of one replanning period. The social force alone follows a
  // pedestrian into a passage at 0.6 m and runs into it when it stops in the gap. A stalled robot
  // keeps no headway: the deadlock breaker edges it in. Deceleration 0 disables it.
  struct Headway {
    double deceleration = 1.0;    // m/s^2, below the base's 1.5 m/s^2 so the tracker keeps up
    double reaction_time = 0.4;   // s: the plan a robot executes is up to one period old
    double margin = 0.1;          // m of gap kept when stopped
    double range = 2.0;           // m of gap beyond which entities are ignored
    double oncoming_speed = 0.2;  // m/s: entities closing faster than this are left to the forces
    // Throws std::invalid_argument naming the field (prefix + field: what) when out of range.
    void Validate(const char* prefix) const;
  } headway;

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
