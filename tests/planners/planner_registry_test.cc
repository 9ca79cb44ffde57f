// The planner registry: every name builds the planner it names with its own typed options, the
// name wins over options it fixes, and bad names or missing options are one-line errors.
#include "sage_core/planners/planner_registry.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace sage {
namespace {

const std::string kCheckpoint = std::string(SAGE_SOURCE_DIR) + "/checkpoints/sage_sim_controlled.ckpt";

std::string ErrorOf(const std::string& name, const PlannerOptions& options) {
  try {
    MakePlanner(name, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerRegistryTest, EveryNameBuildsThePlannerItNames) {
  PlannerOptions options;
  options.sage.checkpoint = kCheckpoint;
  for (const std::string& name : PlannerNames()) {
    const std::unique_ptr<Planner> planner = MakePlanner(name, options);
    ASSERT_NE(planner, nullptr) << name;
    const std::string expected = name == "sage"            ? "SAGE"
                                 : name == "sage_unguided" ? "SAGE-unguided"
                                                           : name;
    EXPECT_EQ(planner->Name(), expected);
  }
  EXPECT_EQ(PlannerNames().size(), 6u);
}

TEST(PlannerRegistryTest, TheNameFixesWhatItStandsForAndOptionsReachThePlanner) {
  PlannerOptions options;
  options.sage.checkpoint = kCheckpoint;
  options.sage.num_samples = 3;
  options.sage.stride = 25;
  options.sage.compute_unguided = true;
  options.sage.guided = false;  // "sage" means guided whatever the options say
  auto guided = MakePlanner("sage", options);
  const auto* sage = dynamic_cast<const SagePlanner*>(guided.get());
  ASSERT_NE(sage, nullptr);
  EXPECT_TRUE(sage->config().guided);
  EXPECT_TRUE(sage->config().compute_unguided);
  EXPECT_EQ(sage->config().num_samples, 3);
  EXPECT_EQ(sage->config().stride, 25);
  auto unguided = MakePlanner("sage_unguided", options);
  const auto* plain = dynamic_cast<const SagePlanner*>(unguided.get());
  ASSERT_NE(plain, nullptr);
  EXPECT_FALSE(plain->config().guided);
  EXPECT_FALSE(plain->config().compute_unguided);  // only with guidance

  // "constant_velocity" extrapolates even when the options ask for the goal.
  options.constant_velocity.mode = ConstantVelocityOptions::Mode::kTowardGoal;
  EXPECT_EQ(MakePlanner("constant_velocity", options)->Name(), "constant_velocity");
}

TEST(PlannerRegistryTest, BadNamesAndMissingCheckpointsAreOneLineErrors) {
  const PlannerOptions options;
  EXPECT_EQ(ErrorOf("magic", options),
            "unknown planner 'magic' (known: sage, sage_unguided, constant_velocity, "
            "constant_velocity_goal, social_force, orca)");
  EXPECT_EQ(ErrorOf("sage", options), "planner sage: --checkpoint is required");
  EXPECT_EQ(ErrorOf("sage_unguided", options), "planner sage_unguided: --checkpoint is required");
  EXPECT_EQ(ErrorOf("social_force", options), "");
}

}  // namespace
}  // namespace sage
