// Builds from the simulation exactly what a planner sees (SPEC sections 2-4): 8-step histories at
// 0.4 s of every agent, each robot's current (x, y, vx, vy) and heading, final and local goals,
// roles, geometry and the static obstacles.
#pragma once

#include <deque>
#include <vector>

#include "controllers/pose2.h"
#include "harness/entity_driver.h"
#include "sage_core/observation.h"
#include "world/route.h"
#include "world/scenario.h"

namespace sage {

class Observer {
 public:
  // routes[j]: robot j's route (world/scenario_routes.h); its local goal is taken from it.
  Observer(const Scenario& scenario, Layout layout, std::vector<Route> routes);

  // Records one history sample of every agent; call every kStepDt of scenario time.
  void Record(const std::vector<Pose2>& robots, const std::vector<EntityState>& entities);

  // The observation at time t. Robot velocities come from the last two recorded positions (the
  // paper's estimate), headings from the measured yaw (a real robot knows its own heading).
  // Missing early history steps copy the earliest sample and are masked invalid.
  Observation Build(double t, const std::vector<Pose2>& robots) const;

 private:
  SafetyProfile profile_;
  Layout layout_;  // its obstacles go into every observation
  std::vector<Eigen::Vector2d> goals_;
  std::vector<Route> routes_;
  std::vector<Eigen::Vector2d> robot_geometry_;
  std::vector<EntityState> entity_info_;                    // role and geometry
  std::deque<std::vector<Eigen::Vector2d>> robot_samples_;  // newest last, at most kObsSteps
  std::deque<std::vector<Eigen::Vector2d>> entity_samples_;
};

}  // namespace sage
