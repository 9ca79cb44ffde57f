#include "sage_core/planners/robot_stall.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sage {

void StallTest::Validate(const char* prefix) const {
  const std::string p(prefix);
  if (!std::isfinite(distance) || distance < 0.0 || distance > 10.0) {
    throw std::invalid_argument(p + "stall_distance: must be in [0, 10] m");
  }
  if (steps < 1 || steps > kObsSteps - 1) {
    throw std::invalid_argument(p + "stall_steps: must be in [1, " + std::to_string(kObsSteps - 1) +
                                "]");
  }
}

bool RobotStalled(const RobotObservation& robot, const StallTest& test, double d_goal) {
  if (test.distance <= 0.0) return false;
  const int first = kObsSteps - 1 - test.steps;
  for (int i = first; i < kObsSteps; ++i) {
    if (!robot.valid[i]) return false;
  }
  if ((robot.goal - robot.position).norm() <= d_goal) return false;
  return (robot.history[kObsSteps - 1] - robot.history[first]).norm() < test.distance;
}

}  // namespace sage
