// Training/evaluation windows (sage::SceneWindow) cut from a scenario with recorded entity
// trajectories and robot expert trajectories: the generated episodes seen as a dataset.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sage_core/data/window.h"
#include "world/scenario.h"

namespace sage {

struct ScenarioWindowOptions {
  int max_entities = 50;  // nearest to any robot at t = 0 are kept
  int stride = 1;         // steps between consecutive t0
  // Grid step of the first t0. Below kObsSteps - 1 the earliest history steps precede the
  // recording and are masked (copies of the first sample), as at the harness's first planning
  // instants, when robots stand at their starts with no history yet.
  int first_step = kObsSteps - 1;
  Eigen::Vector2d robot_geometry = Eigen::Vector2d(0.6, 0.5);  // (length, width), SPEC 2
};

// One window for every t0 (on the 0.4 s grid from scenario time 0, from first_step on) with
// kPredSteps future steps covered by every robot's expert trajectory. Robots: history, p^0,
// velocity from the last two observed positions, heading theta^0 by SPEC section 3 (the start
// yaw while fewer than two positions are observed), the
// assigned goal (RobotSpec::goal, not the future endpoint) and the local goal along its route
// (world/route.h LocalGoal, exactly as the harness observer computes it). Entities: those with a
// recorded trajectory that covers t0, nearest first, with masked histories and futures. Robot and
// entity ids are their indices in the scenario. Throws ScenarioError when a robot has no expert
// trajectory, a trajectory's step is not kStepDt, a robot's goal has no route or first_step is
// outside [0, kObsSteps - 1].
std::vector<SceneWindow> ScenarioWindows(const Scenario& scenario,
                                         const ScenarioWindowOptions& options = {});

}  // namespace sage
