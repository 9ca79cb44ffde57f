// The tiny SAGE checkpoint of the embodied tests, and a check that it plans: an untrained small
// model gives noise-shaped plans, which is all the closed-loop plumbing tests need.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sage_core/model/checkpoint.h"
#include "sage_core/model/synthetic_windows.h"
#include "sage_core/planners/sage_planner.h"
#include "tests/model/model_test_util.h"

namespace sage::testing {

const std::string& TinyCheckpoint() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("sage_embodied_tests_tiny." + std::to_string(::getpid()) + ".ckpt"))
                              .string();
    torch::manual_seed(5);
    SageModel model(SmallConfig());
    SaveCheckpoint(p, model, {});
    return p;
  }();
  return path;
}

namespace {

TEST(EmbodiedTinyModelTest, TheTestCheckpointLoadsAndPlansFiniteVelocities) {
  SagePlannerConfig config;
  config.checkpoint = TinyCheckpoint();
  config.num_samples = 4;
  config.stride = 25;
  SagePlanner planner(config);
  const PlanSet plan = planner.Plan(MakeSyntheticObservation(2, 3, 1), 9);
  ASSERT_EQ(plan.chosen.size(), 2u);
  ASSERT_EQ(plan.robot_samples.size(), 4u);
  for (const auto& sequence : plan.chosen) {
    for (const auto& v : sequence) EXPECT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y()));
  }
}

}  // namespace
}  // namespace sage::testing
