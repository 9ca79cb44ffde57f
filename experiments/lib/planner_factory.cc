#include "experiments/lib/planner_factory.h"

#include <stdexcept>

#include "sage_core/planners/constant_velocity.h"
#include "sage_core/planners/social_force_planner.h"

namespace sage {

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> kNames = {
      "sage", "sage_unguided", "constant_velocity", "constant_velocity_goal", "social_force"};
  return kNames;
}

std::unique_ptr<Planner> MakePlanner(const PlannerChoice& choice) {
  if (choice.name == "constant_velocity" || choice.name == "constant_velocity_goal") {
    ConstantVelocityOptions options;
    options.mode = choice.name == "constant_velocity"
                       ? ConstantVelocityOptions::Mode::kExtrapolate
                       : ConstantVelocityOptions::Mode::kTowardGoal;
    return std::make_unique<ConstantVelocityPlanner>(options);
  }
  if (choice.name == "social_force") return std::make_unique<SocialForcePlanner>();
  if (choice.name == "sage" || choice.name == "sage_unguided") {
    throw std::invalid_argument("planner " + choice.name + ": not available in this build yet");
  }
  throw std::invalid_argument("unknown planner '" + choice.name + "'");
}

}  // namespace sage
