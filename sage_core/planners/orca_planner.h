// The ORCA baseline planner (van den Berg, Guy, Lin and Manocha 2011, "Reciprocal n-body collision
// avoidance"): every robot rolled forward under optimal reciprocal collision avoidance.
#pragma once

#include <string>

#include "sage_core/planner.h"
#include "sage_core/planners/robot_stall.h"

namespace sage {

struct OrcaPlannerOptions {
  // Horizons of the velocity obstacles of other agents and of the static obstacles (s). CrowdNav's
  // ORCA uses 5 s for both; among the suite's 12 social-force entities that froze the robot
  // (it yields to everything within 5 s): on 40 training-split scenes (sage_generate --split
  // train, N_r = 1) 5 / 5 s reached 21 goals, 2 / 1 s 25, and with a 0.05 m margin 27 (no
  // contact in either), so the defaults are 2 s, 1 s and 0.05 m.
  double time_horizon = 2.0;
  double obstacle_time_horizon = 1.0;
  double neighbor_distance = 10.0;  // agents (centres) further than this are ignored (m)
  int max_neighbors = 10;           // the nearest robots and entities considered
  // Added to the robot's circumscribed radius (m): the plans are holonomic, and the
  // differential-drive robot lags behind them while turning (Alonso-Mora et al.'s tracking
  // error bound, as a constant): the circumscribed radius (0.39 m) already exceeds the 0.25 m
  // half-width by 0.14 m, so 0.05 m suffices for the harness tracker's error.
  double radius_margin = 0.05;
  double cruise_speed = 1.0;  // preferred speed toward the local goal (m/s), capped by max_speed
  // The ORCA speed disc (m/s), capped by the profile's v_max. Equal to the cruise speed as in
  // CrowdNav: avoiding by speeding up asks the robot for accelerations it does not have.
  double max_speed = 1.0;
  // Deceleration of the preferred speed toward the final goal (m/s^2): the preferred speed is
  // at most sqrt(2 a d) at distance d, so the robot stops on the goal instead of overshooting.
  double stop_deceleration = 1.0;
  double internal_dt = 0.1;  // ORCA step of the roll-out (s); must divide kStepDt = 0.4 s
  // Share of the avoidance the robot takes against an entity, in (0, 1]; larger yields more.
  // 0.5, ORCA's reciprocal assumption, as CrowdNav's ORCA baseline treats humans: the literature's
  // baseline. No entity here runs ORCA, but replanning every 0.4 s re-takes the half left over, so
  // the robot still clears a pedestrian that ignores it; 1 (a velocity obstacle) makes it back
  // away from every approaching pedestrian, which in the example scenes herded robots into walls
  // and into each other in the bottleneck and corridor without more successes.
  double entity_responsibility = 0.5;
  // Angle (rad) by which relative velocities are turned clockwise before their projection on a
  // velocity obstacle: exactly head-on or symmetric encounters (swaps, crosses), whose ORCA
  // projection is a tie that leaves both agents braking, resolve by keeping to the right.
  double pass_right_bias = 0.05;
  // The deadlock breaker: a robot that has stalled short of its goal (robot_stall.h) takes this
  // share against entities instead, so it edges into a passage that the aware crowd then opens
  // for it, instead of waiting at the mouth while the crowd waits for it. 1 disables it.
  StallTest stall;
  double stall_entity_responsibility = 0.25;
  double stall_time_horizon = 0.5;  // s, against entities
  double stall_radius = 0.3;        // m, the robot's own radius against entities

  // Throws std::invalid_argument("orca: <option>: <what>") for a NaN, non-positive or
  // out-of-range value.
  void Validate() const;
};

// Entities move at the constant velocity of their last two valid history positions and are
// avoided with entity_responsibility; robots avoid each other reciprocally (1/2 each) and the
// static obstacles (box edges, cylinders as 16-gons) fully, heading for their local goals along
// their routes at the cruise speed and stopping on the final goal. The plan is the 0.4 s finite
// differences of the rolled-out robot positions. One sample.
class OrcaPlanner : public Planner {
 public:
  explicit OrcaPlanner(OrcaPlannerOptions options = {});  // validates the options
  std::string Name() const override { return "orca"; }
  PlanSet Plan(const Observation& observation, uint64_t seed) override;
  const OrcaPlannerOptions& options() const { return options_; }

 private:
  OrcaPlannerOptions options_;
};

}  // namespace sage
