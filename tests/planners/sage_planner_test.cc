#include "sage_core/planners/sage_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sage_core/model/synthetic_windows.h"
#include "tests/model/model_test_util.h"

namespace sage {
namespace {

using testing::SmallConfig;

SagePlanner SmallPlanner(SagePlannerConfig config) {
  torch::manual_seed(41);
  return SagePlanner(std::move(config), SageModel(SmallConfig()));
}

TEST(SagePlannerTest, ReturnsFinitePlansOfTheRightShapeAndChoosesLowestEnergy) {
  SagePlannerConfig config;
  config.compute_unguided = true;
  SagePlanner planner = SmallPlanner(config);
  Observation o = MakeSyntheticObservation(/*robots=*/2, /*entities=*/5, /*seed=*/3);
  // A far-away walker is not perceived: predicted at constant velocity.
  EntityObservation far;
  far.id = 99;
  for (int t = 0; t < kObsSteps; ++t) far.history[t] = Eigen::Vector2d(50.0 + 0.5 * t, 40.0);
  far.valid.fill(true);
  o.entities.push_back(far);
  const PlanSet plan = planner.Plan(o, 7);
  ASSERT_EQ(plan.robot_samples.size(), 20u);
  ASSERT_EQ(plan.entity_samples.size(), 20u);
  ASSERT_EQ(plan.sample_energy.size(), 20u);
  ASSERT_EQ(plan.unguided_robot_samples.size(), 20u);
  for (int s = 0; s < 20; ++s) {
    ASSERT_EQ(plan.robot_samples[s].size(), 2u);
    ASSERT_EQ(plan.entity_samples[s].size(), 6u);
    for (const auto& seq : plan.robot_samples[s]) {
      for (const auto& v : seq) EXPECT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y()));
    }
    for (const auto& v : plan.entity_samples[s][5])
      EXPECT_TRUE(v.isApprox(Eigen::Vector2d(1.25, 0.0)));
    EXPECT_TRUE(std::isfinite(plan.sample_energy[s]));
    EXPECT_GE(plan.sample_energy[s], plan.sample_energy[plan.chosen_sample]);
  }
  EXPECT_EQ(plan.chosen.size(), 2u);
  EXPECT_EQ(plan.chosen[1][3], plan.robot_samples[plan.chosen_sample][1][3]);
  EXPECT_NE(plan.choice.find("lowest energy J="), std::string::npos) << plan.choice;
  EXPECT_NE(plan.choice.find("of 20 guided samples"), std::string::npos) << plan.choice;
  EXPECT_GT(plan.timing.total_ms, 0.0);
  EXPECT_GT(plan.timing.encoder_ms, 0.0);
  EXPECT_GT(plan.timing.denoiser_ms, 0.0);
  EXPECT_GT(plan.timing.guidance_ms, 0.0);
  EXPECT_EQ(planner.Name(), "SAGE");
}

TEST(SagePlannerTest, DeterministicPerSeedAndFixedSeedModeIgnoresTheCallSeed) {
  SagePlannerConfig config;
  config.num_samples = 4;
  config.stride = 25;
  SagePlanner planner = SmallPlanner(config);
  const Observation o = MakeSyntheticObservation(1, 3, 4);
  const PlanSet a = planner.Plan(o, 1), b = planner.Plan(o, 1), c = planner.Plan(o, 2);
  EXPECT_EQ(a.robot_samples, b.robot_samples);
  EXPECT_NE(a.robot_samples, c.robot_samples);
  config.seed_mode = "fixed";
  config.fixed_seed = 1;
  SagePlanner fixed = SmallPlanner(config);
  EXPECT_EQ(fixed.Plan(o, 999).robot_samples, a.robot_samples);
}

TEST(SagePlannerTest, ConfigReadsEverySwitchAndRejectsUnknownFields) {
  const nlohmann::json j = {{"guided", false},
                            {"lambda", 0.1},
                            {"num_samples", 8},
                            {"weights", {{"w_goal", 0.5}, {"use_soc", false}}}};
  const SagePlannerConfig c = SagePlannerConfigFromJson(j, "planner.json");
  EXPECT_FALSE(c.guided);
  EXPECT_DOUBLE_EQ(c.guidance.lambda, 0.1);
  EXPECT_EQ(c.num_samples, 8);
  EXPECT_DOUBLE_EQ(c.guidance.weights.w_goal, 0.5);
  EXPECT_FALSE(c.guidance.weights.use_soc);
  EXPECT_EQ(SagePlannerConfigFromJson(ToJson(c), "x").guidance.weights.w_goal, 0.5);
  try {
    SagePlannerConfigFromJson({{"weights", {{"w_gaol", 1.0}}}}, "planner.json");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("planner.json: weights.w_gaol: unknown key (allowed: ", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace sage
