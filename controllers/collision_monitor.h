// A velocity safety filter for a differential-drive robot, in the manner of ROS 2 Nav2's collision
// monitor: it slows the commanded forward speed so that the robot's own motion does not bring it
// within a margin of a person, a vehicle, a teammate or a wall over the next half second.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controllers/pose2.h"
#include "world/layout.h"

namespace sage {

// The defaults are the setting chosen on the embodied suite's probes (docs/EMBODIED.md, "The
// collision monitor"): longer horizons, wider margins and moving the people on at their present
// velocities all stopped robots for people who would have made way, and cost more successes.
struct CollisionMonitorConfig {
  double horizon = 0.5;  // s looked ahead, holding the command (and the bodies' velocities)
  double step = 0.1;     // s between the instants checked
  double margin = 0.02;  // m kept between the robot's outline and a body or wall
  // Whether bodies move on at their velocities over the horizon; false holds them where they are
  // (as Nav2's monitor does), which brakes only for what the robot itself drives into.
  bool predict_bodies = false;
  // m/s the monitor never slows the robot below: the crowd makes way for a robot that edges in
  // (as the planners' deadlock breakers do) and not for one that stands. Below the at-fault
  // threshold (0.1 m/s, world/SCENARIO.md), a contact it makes at this speed is not at fault;
  // 0 stops the robot short of every body. Walls and bodies that do not yield (teammates) stop
  // it whatever this is.
  double creep_speed = 0.08;
};

// Throws std::invalid_argument naming the field unless horizon, step and margin are finite, step
// and horizon positive, step <= horizon, margin >= 0 and creep_speed in [0, 0.1].
void ValidateCollisionMonitorConfig(const CollisionMonitorConfig& config);

// A body the robot must not drive into, moving at constant velocity over the horizon: an oriented
// box (half_extents > 0) or, with zero half extents, a disc of `radius`.
struct MonitoredBody {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double heading = 0.0;
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();
  double radius = 0.0;
  // Whether it makes way for a robot that edges in (people, cyclists, drivers): the creep speed
  // applies to it. A teammate, planned by the same planner, does not.
  bool yields = true;
};

// Distance from p to the body's boundary (negative inside).
double DistanceToBody(const MonitoredBody& body, const Eigen::Vector2d& p);

// Distance between two bodies: exact when they are apart (for two convex outlines the nearest
// points include a corner of one of them), a lower bound on the depth when they overlap.
double DistanceBetween(const MonitoredBody& a, const MonitoredBody& b);

struct CollisionMonitorResult {
  double scale = 1.0;        // applied to the commanded forward speed (1: untouched)
  double omega_scale = 1.0;  // applied to the commanded yaw rate (below 1 only when standing)
  enum class Cause { kNone, kBody, kWall };
  Cause cause = Cause::kNone;  // what the full command would have closed on
  int body = -1;               // its index in the bodies given, for kBody
};

// The filter. A command is unsafe when, at some checked instant, the robot's outline driven by it
// comes nearer than the margin to a body or wall *and* nearer than it would be standing still: a
// robot may stand where someone walks into it, turn on the spot, move along a wall it already
// touches and back out of contact, but not close in. The forward speed is scaled by the largest
// factor (to 1/64) whose motion is safe, the yaw rate kept; standing still is always safe by that
// definition, so the filter never has to choose between two unsafe commands. Where even turning
// on the spot would close in (the outline's corners sweep), the robot stands and its yaw rate is
// scaled likewise.
class CollisionMonitor {
 public:
  // Throws std::invalid_argument as ValidateCollisionMonitorConfig. `layout` must outlive it.
  CollisionMonitor(const CollisionMonitorConfig& config, const Layout& layout);

  // robot_half_extents: the robot's outline, a box about its pose (length, width halved).
  // bodies[self], when self >= 0, is the robot itself and is passed over.
  CollisionMonitorResult Limit(const Pose2& pose, const Eigen::Vector2d& robot_half_extents,
                               double v, double omega, const std::vector<MonitoredBody>& bodies,
                               int self = -1) const;

  const CollisionMonitorConfig& config() const { return config_; }

 private:
  // The first cause that the speed v (yaw rate omega) closes on among the walls and the bodies
  // `near` lists, kNone when it is safe.
  CollisionMonitorResult Check(const Pose2& pose, const Eigen::Vector2d& robot_half_extents,
                               double v, double omega, const std::vector<MonitoredBody>& bodies,
                               const std::vector<int>& near, double wall_gap_standing) const;
  // Distance from the robot's outline to the nearest wall or island.
  double WallGap(const MonitoredBody& robot) const;

  CollisionMonitorConfig config_;
  std::vector<MonitoredBody> walls_;  // the layout's obstacles as bodies
};

}  // namespace sage
