// A planner that returns a plan read from a file, so that the harness can execute any planner's
// plan open loop and compare its kinematics as planned with the executed motion.
#pragma once

#include <string>

#include "harness/plan_file.h"
#include "sage_core/planner.h"

namespace sage {

class FixedPlanPlanner : public Planner {
 public:
  explicit FixedPlanPlanner(PlanFile plan, std::string source)
      : plan_(std::move(plan)), source_(std::move(source)) {}
  std::string Name() const override { return "plan_file"; }
  PlanSet Plan(const Observation& observation, uint64_t seed) override;

 private:
  PlanFile plan_;
  std::string source_;
};

}  // namespace sage
