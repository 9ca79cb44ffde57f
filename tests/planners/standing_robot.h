// A robot observed standing still for its whole history, for the planner tests' hand-made
// scenes: no velocity, every history point valid.
#pragma once

#include <Eigen/Core>

#include "sage_core/observation.h"

namespace sage {

inline RobotObservation StandingRobot(const Eigen::Vector2d& at, const Eigen::Vector2d& goal) {
  RobotObservation r;
  r.goal = goal;
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = at;
    r.valid[i] = true;
  }
  r.position = at;
  r.velocity.setZero();
  return r;
}

}  // namespace sage
