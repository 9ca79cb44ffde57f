// Builds from the simulation exactly what a planner sees (SPEC sections 2-4): 8-step histories at
// 0.4 s of every agent, each robot's current (x, y, vx, vy) and heading, goals, roles, geometry.
#pragma once

#include <deque>
#include <vector>

#include "controllers/pose2.h"
#include "harness/entity_driver.h"
#include "sage_core/observation.h"
#include "world/scenario.h"

namespace sage {

class Observer {
 public:
  Observer(const Scenario& scenario, const std::vector<Obstacle>& obstacles);

  // Records one history sample of every agent; call every kStepDt of scenario time.
  void Record(const std::vector<Pose2>& robots, const std::vector<EntityState>& entities);

  // The observation at time t. Robot velocities come from the last two recorded positions (the
  // paper's estimate), headings from the measured yaw (a real robot knows its own heading).
  // Missing early history steps copy the earliest sample and are masked invalid.
  Observation Build(double t, const std::vector<Pose2>& robots) const;

  // Goal of robot j (mutable: experiments move waypoints).
  void SetGoal(int robot, const Eigen::Vector2d& goal) { goals_.at(robot) = goal; }

 private:
  SafetyProfile profile_;
  std::vector<Obstacle> obstacles_;
  std::vector<Eigen::Vector2d> goals_;
  std::vector<Eigen::Vector2d> robot_geometry_;
  std::vector<EntityState> entity_info_;                    // role and geometry
  std::deque<std::vector<Eigen::Vector2d>> robot_samples_;  // newest last, at most kObsSteps
  std::deque<std::vector<Eigen::Vector2d>> entity_samples_;
};

}  // namespace sage
