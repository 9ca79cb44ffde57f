#include "sage_core/model/scene_batch.h"

#include <gtest/gtest.h>

#include "sage_core/model/model_error.h"
#include "world/safety_profile.h"

namespace sage {
namespace {

// Two robots and two pedestrians with hand-picked positions.
SceneWindow HandWindow() {
  SceneWindow w;
  w.source = "hand";
  w.observation.profile = *ProfileByName("eth_ucy");
  for (int j = 0; j < 2; ++j) {
    RobotObservation r;
    r.position = Eigen::Vector2d(2.0 * j, 1.0);  // origin = (1, 1)
    r.velocity = Eigen::Vector2d(1.0, 0.0);
    r.goal = r.position + Eigen::Vector2d(4.8, 0.0);
    r.history.fill(r.position);
    r.valid.fill(true);
    w.observation.robots.push_back(r);
    FuturePositions f;
    for (int t = 0; t < kPredSteps; ++t) f[t] = r.position + Eigen::Vector2d(0.4 * (t + 1), 0.0);
    w.truth.robot_future.push_back(f);
  }
  for (int i = 0; i < 2; ++i) {
    EntityObservation e;
    e.role = Role::kPha;
    for (int t = 0; t < kObsSteps; ++t)
      e.history[t] = Eigen::Vector2d(1.0, 2.0 + i - 0.2 * (7 - t));
    e.valid.fill(true);
    e.valid[0] = false;  // first step not observed: holds a copy of step 1
    e.history[0] = e.history[1];
    w.observation.entities.push_back(e);
    FuturePositions f;
    FutureMask m;
    for (int t = 0; t < kPredSteps; ++t) {
      f[t] = e.history.back() + Eigen::Vector2d(0.0, 0.2 * (t + 1));
      m[t] = true;
    }
    w.truth.entity_future.push_back(f);
    w.truth.entity_future_valid.push_back(m);
  }
  w.truth.entity_future_valid[1][5] = false;  // steps 5 and 6 of entity 1 lose an end
  return w;
}

TEST(SceneBatchTest, FeaturesTargetsAndMasksMatchHandComputation) {
  ModelConfig config;
  config.norm.position_scale = 2.0;
  config.norm.velocity_scale = 0.5;
  const SceneWindow w = HandWindow();
  SceneBatchOptions options;
  options.with_energy = true;
  const SceneBatch b = BuildSceneBatch({&w}, config, options);
  ASSERT_EQ(b.max_robots, 2);
  ASSERT_EQ(b.max_entities, 2);
  EXPECT_EQ(b.origin[0], Eigen::Vector2d(1.0, 1.0));
  // Robot 1 at (2, 1): scene frame (1, 0) / 2; velocity (1, 0) / 0.5; goal offset 4.8 / 2.
  EXPECT_FLOAT_EQ(b.robot_state[0][1][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(b.robot_state[0][1][1].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(b.robot_state[0][1][2].item<float>(), 2.0f);
  EXPECT_FLOAT_EQ(b.robot_goal[0][1][0].item<float>(), 2.4f);
  // Robot target: 0.4 m per 0.4 s = 1 m/s -> 2 normalised, every step valid.
  EXPECT_FLOAT_EQ(b.target[0][0][3][0].item<float>(), 2.0f);
  EXPECT_TRUE(b.target_mask[0][1].all().item<bool>());
  // Entity 0 (agent 2): 0.2 m per step in y = 0.5 m/s -> 1 normalised.
  EXPECT_FLOAT_EQ(b.target[0][2][0][1].item<float>(), 1.0f);
  // Entity 1 (agent 3): future step 5 missing invalidates velocity steps 5 and 6 only.
  const auto m = b.target_mask[0][3];
  for (int t = 0; t < kPredSteps; ++t) EXPECT_EQ(m[t].item<bool>(), t != 5 && t != 6) << t;
  EXPECT_FLOAT_EQ(b.target[0][3][5][1].item<float>(), 0.0f);
  // History: valid flag, velocity zero across the unobserved first step, 0.5 m/s after.
  EXPECT_FLOAT_EQ(b.entity_history[0][0][0][4].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(b.entity_history[0][0][1][3].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(b.entity_history[0][0][2][3].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(b.entity_history[0][0][2][4].item<float>(), 1.0f);
  // Energy context in scene-frame metres.
  EXPECT_FLOAT_EQ(b.energy.robot_p0[0][0][0].item<float>(), -1.0f);
  EXPECT_FLOAT_EQ(b.energy.robot_goal[0][0][0].item<float>(), 3.8f);
  EXPECT_FLOAT_EQ(b.energy.entity_sigma[0][1][0].item<float>(), 2.0f);
  EXPECT_EQ(b.agent_role[0][0].item<int64_t>(), 3);
  EXPECT_EQ(b.agent_role[0][2].item<int64_t>(), 0);
}

TEST(SceneBatchTest, PaddingIsMaskedAndRotationTurnsVelocities) {
  ModelConfig config;
  SceneWindow a = HandWindow();
  SceneWindow b = HandWindow();
  b.observation.robots.pop_back();
  b.truth.robot_future.pop_back();
  b.observation.entities.clear();
  b.truth.entity_future.clear();
  b.truth.entity_future_valid.clear();
  SceneBatchOptions options;
  options.rotations = {0.0, std::acos(-1.0) / 2};
  const SceneBatch batch = BuildSceneBatch({&a, &b}, config, options);
  EXPECT_EQ(batch.robot_mask[1].sum().item<int64_t>(), 1);
  EXPECT_EQ(batch.entity_mask[1].sum().item<int64_t>(), 0);
  EXPECT_FALSE(batch.agent_mask[1][1].item<bool>());
  EXPECT_FALSE(batch.target_mask[1][2].any().item<bool>());
  // Rotated by 90 degrees: the robot's +x velocity becomes +y.
  EXPECT_NEAR(batch.target[1][0][0][0].item<float>(), 0.0f, 1e-6);
  EXPECT_NEAR(batch.target[1][0][0][1].item<float>(), 1.0f / config.norm.velocity_scale, 1e-6);
}

TEST(SceneBatchTest, GoalInputLocalConditionsOnTheLocalGoalWhereThereIsOne) {
  ModelConfig config;
  config.norm.position_scale = 2.0;
  SceneWindow w = HandWindow();
  w.observation.robots[0].local_goal = Eigen::Vector2d(1.0, 3.0);  // robot 0 at (0, 1)
  SceneBatchOptions options;
  options.with_energy = true;
  const SceneBatch final_goal = BuildSceneBatch({&w}, config, options);
  config.encoder.goal_input = "local";
  const SceneBatch local_goal = BuildSceneBatch({&w}, config, options);
  // Final: (4.8, 0) / 2 for both robots. Local: robot 0's offset (1, 2) / 2; robot 1 has no
  // local goal and keeps its final one.
  EXPECT_FLOAT_EQ(final_goal.robot_goal[0][0][0].item<float>(), 2.4f);
  EXPECT_FLOAT_EQ(local_goal.robot_goal[0][0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(local_goal.robot_goal[0][0][1].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(local_goal.robot_goal[0][1][0].item<float>(), 2.4f);
  // J_goal's target follows: the local goal (1, 3) in the scene frame centred on (1, 1).
  EXPECT_FLOAT_EQ(final_goal.energy.robot_goal[0][0][0].item<float>(), 3.8f);
  EXPECT_FLOAT_EQ(local_goal.energy.robot_goal[0][0][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(local_goal.energy.robot_goal[0][0][1].item<float>(), 2.0f);

  w.observation.robots[0].local_goal->y() = std::nan("");
  EXPECT_THROW(BuildSceneBatch({&w}, config), ModelError);
}

TEST(SceneBatchTest, RejectsNonFiniteInputWithOneLineError) {
  ModelConfig config;
  SceneWindow w = HandWindow();
  w.observation.robots[1].goal.x() = std::nan("");
  try {
    BuildSceneBatch({&w}, config);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("robots[1].goal is not finite"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sage
