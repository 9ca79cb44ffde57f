// SAGE itself in the closed loop: the shipped checkpoint of the main job drives a MuJoCo robot to
// its goal 10 m away, which the checkpoint it replaced never did (it wandered near its start).
// Avoiding a pedestrian who crosses the path is not asserted yet: with a replayed walker crossing
// at x = 0 (x from -5 to 5, the walker from y = -5.5 at 1 m/s) the robot reaches its goal in 8 of 8 seeds but touches the
// walker in 6 (docs/EMBODIED.md); the assertion comes with the model that passes it.
#include <gtest/gtest.h>

#include "harness/episode.h"
#include "harness_test_util.h"
#include "sage_core/planners/sage_planner.h"

namespace sage {
namespace {

TEST(SageClosedLoopTest, ShippedCheckpointDrivesToItsGoal) {
  SagePlannerConfig config;
  config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled.ckpt";
  SagePlanner sage(config);
  for (const uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Scenario s = testing::OpenScenario();  // (-5, 0) to (5, 0), nobody else
    s.seed = seed;
    const EpisodeResult r = RunEpisode(s, sage, {}, testing::TempDir("sage_drives"));
    ASSERT_FALSE(r.failed) << r.failure;
    const RobotMetrics& m = r.robots[0];
    EXPECT_TRUE(m.success()) << "final distance " << m.final_goal_distance << " m";
    // 10 m at the model's cruise of about 0.8-1 m/s, with the start from rest: well inside the
    // 30 s limit; a plan that wanders would not be.
    EXPECT_GT(m.time_to_goal, 0.0);
    EXPECT_LT(m.time_to_goal, 20.0);
    EXPECT_LT(m.path_length, 1.3 * 9.5);  // about the straight line (the goal counts at 0.5 m)
  }
}

}  // namespace
}  // namespace sage
