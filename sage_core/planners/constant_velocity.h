// The Constant Velocity baseline planner: one deterministic plan per robot, either extrapolating
// the robot's current velocity or heading straight for its goal.
#pragma once

#include <string>

#include "sage_core/planner.h"

namespace sage {

struct ConstantVelocityOptions {
  enum class Mode {
    kExtrapolate,  // v^t = the robot's current velocity (the paper's baseline on recorded data)
    kTowardGoal,   // straight to the local goal at max(|v0|, cruise) <= v_max, stopping on it
  };
  Mode mode = Mode::kExtrapolate;
  double cruise_speed = 1.0;  // m/s, toward_goal only
};

class ConstantVelocityPlanner : public Planner {
 public:
  explicit ConstantVelocityPlanner(ConstantVelocityOptions options = {});
  std::string Name() const override;  // "constant_velocity" or "constant_velocity_goal"
  PlanSet Plan(const Observation& observation, uint64_t seed) override;

 private:
  ConstantVelocityOptions options_;
};

}  // namespace sage
