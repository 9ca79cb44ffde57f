// SAGE itself in the closed loop: the shipped checkpoint of the main job drives a MuJoCo robot to
// its goal 10 m away, and gets past a pedestrian who walks across its path without touching her.
// The checkpoint before it reached the goal too but touched the walker in 6 of 8 seeds; the one
// before that wandered near its start. In the goal frame it does the same heading north and west,
// and the main job's planner (the goal-frame fine-tune, arriving through its goal) passes her too.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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

// A walker crosses the robot's straight path at x = 0, from y = -5.5 at 1 m/s (replayed, so she
// does not avoid the robot): left alone, the robot at its 1 m/s would meet her there. Over eight
// seeds SAGE must reach the goal without an at-fault contact in at least six (the shipped model:
// seven, one contact), and keep more than 0.7 m from her centre in the median (contact is at
// about 0.6 m: her 0.2 m radius and the robot's 0.39 m circle).
//
// The walker's scenario: the open floor with her on it, 25 s.
Scenario WalkerScenario() {
  Scenario s = testing::OpenScenario();
  s.duration = 25.0;
  s.entities.push_back(testing::CrossingPedestrian());
  return s;
}

// `s` over seeds 1-8: at least six clean passes, and with `median_clearance` a median distance to
// her centre above 0.7 m.
void ExpectPassesTheWalker(SagePlanner& sage, Scenario s, const std::string& dir,
                           bool median_clearance) {
  int clean = 0;
  std::vector<double> clearances;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    s.seed = seed;
    const EpisodeResult r = RunEpisode(s, sage, {}, testing::TempDir(dir));
    ASSERT_FALSE(r.failed) << r.failure;
    const RobotMetrics& m = r.robots[0];
    clean += m.success() ? 1 : 0;
    clearances.push_back(m.min_entity_distance);
    ::testing::Test::RecordProperty("seed_" + std::to_string(seed),
                                    std::string(m.success() ? "success" : "fail") + " clearance " +
                                        std::to_string(m.min_entity_distance));
  }
  EXPECT_GE(clean, 6);
  std::sort(clearances.begin(), clearances.end());
  if (median_clearance) {
    EXPECT_GT(0.5 * (clearances[3] + clearances[4]), 0.7);
  }
}

TEST(SageClosedLoopTest, ShippedCheckpointPassesAPedestrianCrossingItsPath) {
  SagePlannerConfig config;
  config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled.ckpt";
  SagePlanner sage(config);
  ExpectPassesTheWalker(sage, WalkerScenario(), "sage_walker", /*median_clearance=*/true);
}

// OpenScenario (and its walker) turned by `angle` about the origin.
Scenario Turned(Scenario s, double angle) {
  const Eigen::Rotation2Dd rot(angle);
  for (RobotSpec& r : s.robots) {
    r.start = rot * r.start;
    r.goal = rot * r.goal;
    r.yaw += angle;
  }
  for (EntitySpec& e : s.entities) {
    for (Eigen::Vector2d& p : e.trajectory->points) p = rot * p;
  }
  return s;
}

// In the world frame the shipped model drives at about half speed heading west or south
// (docs/EMBODIED.md; north timed out 2-3 m short after 20 s on these seeds); in the goal frame
// every direction is the model's +x, so the robot arrives as it does heading east.
TEST(SageClosedLoopTest, GoalFrameDrivesNorthAndWestAsItDrivesEast) {
  SagePlannerConfig config;
  config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled.ckpt";
  config.frame = "goal";
  SagePlanner sage(config);
  for (const double angle : {M_PI / 2, M_PI}) {
    SCOPED_TRACE("turned by " + std::to_string(angle));
    Scenario s = Turned(testing::OpenScenario(), angle);
    s.seed = 2;
    const EpisodeResult r = RunEpisode(s, sage, {}, testing::TempDir("sage_goal_frame"));
    ASSERT_FALSE(r.failed) << r.failure;
    const RobotMetrics& m = r.robots[0];
    EXPECT_TRUE(m.success()) << "final distance " << m.final_goal_distance << " m";
    EXPECT_GT(m.time_to_goal, 0.0);
    EXPECT_LT(m.time_to_goal, 14.0);  // 9.3-9.8 s on seeds 1-3
    EXPECT_LT(m.path_length, 1.3 * 9.5);
  }
}

// The walker test driven west (the scene turned by 180 degrees) in the goal frame: at least six
// clean passes of eight (seven on the shipped model).
TEST(SageClosedLoopTest, GoalFramePassesThePedestrianHeadingWest) {
  SagePlannerConfig config;
  config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled.ckpt";
  config.frame = "goal";
  SagePlanner sage(config);
  ExpectPassesTheWalker(sage, Turned(WalkerScenario(), M_PI), "sage_walker_west",
                        /*median_clearance=*/false);
}

// The main job's planner: the model fine-tuned in goal frames, sampling in the goal frame and
// arriving through the goal (scripts/main_job.sh).
SagePlannerConfig MainJobPlanner() {
  SagePlannerConfig config;
  config.checkpoint = SAGE_SOURCE_DIR "/checkpoints/sage_sim_controlled_goal_frame.ckpt";
  config.frame = "goal";
  config.arrival = "through";
  return config;
}

// The walker test heading north with the main job's planner: at least six clean passes of eight.
TEST(SageClosedLoopTest, MainJobPlannerPassesThePedestrianHeadingNorth) {
  SagePlanner sage(MainJobPlanner());
  ExpectPassesTheWalker(sage, Turned(WalkerScenario(), M_PI / 2), "sage_walker_north",
                        /*median_clearance=*/true);
}

}  // namespace
}  // namespace sage
