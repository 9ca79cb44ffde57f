#include "harness/fixed_plan_planner.h"

#include <stdexcept>

namespace sage {

PlanSet FixedPlanPlanner::Plan(const Observation& observation, uint64_t /*seed*/) {
  if (observation.robots.size() != plan_.robots.size()) {
    throw std::runtime_error(source_ + ": robots: the plan has " +
                             std::to_string(plan_.robots.size()) + " robots, the scenario " +
                             std::to_string(observation.robots.size()));
  }
  PlanSet set;
  set.robot_samples = {plan_.robots};
  set.chosen = plan_.robots;
  set.choice = "plan file " + source_;
  return set;
}

}  // namespace sage
