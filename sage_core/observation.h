// What a planner sees at one planning instant (SPEC sections 2-4): robot states and goals,
// 8-step entity histories at 0.4 s, roles and geometry. Built by the harness observer and by the
// dataset windows alike, so that a planner cannot tell a simulated scene from a recorded one.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "world/layout.h"
#include "world/plan_timing.h"
#include "world/roles.h"
#include "world/safety_profile.h"

namespace sage {

// Index kObsSteps - 1 is t = 0 (now); index 0 is t = -7. Invalid steps (the agent was not yet
// observed) hold a copy of the earliest valid position, so a consumer that ignores the mask still
// sees a standing agent rather than garbage.
using History = std::array<Eigen::Vector2d, kObsSteps>;
using HistoryMask = std::array<bool, kObsSteps>;

inline History ZeroHistory() {
  History h;
  h.fill(Eigen::Vector2d::Zero());
  return h;
}

struct EntityObservation {
  int id = 0;
  Role role = Role::kPha;
  Eigen::Vector2d geometry = Eigen::Vector2d(0.5, 0.5);  // (length, width); zero = point agent
  History history = ZeroHistory();
  HistoryMask valid{};

  const Eigen::Vector2d& position() const { return history.back(); }
};

struct RobotObservation {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // p^0
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // from the last two observed positions
  double heading = 0.0;                                // theta^0 (SPEC section 3)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();      // the final goal
  // The route point to steer for now (world/route.h LocalGoal); unset where no route is known
  // (recorded data), where it is the final goal.
  std::optional<Eigen::Vector2d> local_goal;
  // Where the plan this robot is executing puts it at t = 1..kPredSteps (world frame, held at
  // its end); empty before its first plan. A planner may keep to its course with it
  // (SagePlannerConfig::selection "consistent").
  std::vector<Eigen::Vector2d> current_plan;
  Eigen::Vector2d geometry = Eigen::Vector2d(0.6, 0.5);
  History history = ZeroHistory();
  HistoryMask valid{};

  const Eigen::Vector2d& LocalOrFinalGoal() const { return local_goal ? *local_goal : goal; }
};

struct Observation {
  double time = 0.0;  // scenario time of t = 0 (s)
  SafetyProfile profile;
  std::vector<RobotObservation> robots;
  std::vector<EntityObservation> entities;
  std::vector<Obstacle> obstacles;  // static walls (the arena boundary first)
};

}  // namespace sage
