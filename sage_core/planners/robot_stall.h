// Whether a robot has stalled short of its goal, read from its observed history: the planners'
// deadlock breaker (the freezing-robot problem of Trautman and Krause in passages and crowds).
#pragma once

#include "sage_core/observation.h"

namespace sage {

// When a baseline planner treats a robot as stalled: it has moved less than `distance` over the
// last `steps` observed 0.4 s steps (all valid) and has not reached its final goal (farther than
// the profile's d_goal). A robot that has just started (fewer valid steps) is not stalled.
struct StallTest {
  double distance = 1.5;  // m over the steps (0.54 m/s on average); 0 disables the test
  int steps = 7;          // 7 steps = 2.8 s, the whole 8-point history

  // Throws std::invalid_argument("<prefix>stall_<field>: <what>") for bad values.
  void Validate(const char* prefix) const;
};

bool RobotStalled(const RobotObservation& robot, const StallTest& test, double d_goal);

}  // namespace sage
