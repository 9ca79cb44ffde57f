#include "experiments/lib/planner_factory.h"

#include <stdexcept>

#include "sage_core/model/sage_planner.h"
#include "sage_core/planners/constant_velocity.h"
#include "sage_core/planners/social_force_planner.h"

namespace sage {

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> kNames = {"sage", "sage_unguided", "constant_velocity",
                                                  "constant_velocity_goal", "social_force"};
  return kNames;
}

std::unique_ptr<Planner> MakePlanner(const PlannerChoice& choice) {
  if (choice.name == "constant_velocity" || choice.name == "constant_velocity_goal") {
    ConstantVelocityOptions options;
    options.mode = choice.name == "constant_velocity" ? ConstantVelocityOptions::Mode::kExtrapolate
                                                      : ConstantVelocityOptions::Mode::kTowardGoal;
    return std::make_unique<ConstantVelocityPlanner>(options);
  }
  if (choice.name == "social_force") return std::make_unique<SocialForcePlanner>();
  if (choice.name == "sage" || choice.name == "sage_unguided") {
    if (choice.checkpoint.empty()) {
      throw std::invalid_argument("planner " + choice.name + ": --checkpoint is required");
    }
    SagePlannerConfig config;
    config.checkpoint = choice.checkpoint;
    config.guided = choice.name == "sage";
    config.compute_unguided = choice.compute_unguided && config.guided;
    config.num_samples = choice.samples;
    config.stride = choice.stride;
    config.two_stage = choice.two_stage;
    config.guidance.lambda = choice.lambda;
    return std::make_unique<SagePlanner>(config);
  }
  throw std::invalid_argument("unknown planner '" + choice.name + "'");
}

}  // namespace sage
