// Routes in the closed loop: the log header holds every robot's route, the baselines follow it
// through the doorway's door and the bottleneck's gap, and an unreachable goal fails before
// anything is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "harness/episode.h"
#include "sage_core/planners/constant_velocity.h"
#include "sage_core/planners/social_force_planner.h"
#include "tests/harness/harness_test_util.h"
#include "world/scenario.h"

namespace sage {
namespace {

using testing::ReadJsonLines;
using testing::TempDir;

// One robot across the divider of the doorway (or the bottleneck), 3 m below its opening: the
// straight line to the goal runs into the dividing wall.
Scenario ThroughTheDivider(LayoutType type) {
  Scenario s;
  s.name = "through";
  s.duration = 40.0;
  s.layout.type = type;
  RobotSpec robot;
  robot.name = "r0";
  robot.start = {-7.0, -3.0};
  robot.goal = {7.0, -3.0};
  s.robots.push_back(robot);
  return s;
}

TEST(RoutesEpisodeTest, BaselinesFollowTheRouteThroughTheGapAndTheDoor) {
  for (const LayoutType type : {LayoutType::kDoorway, LayoutType::kBottleneck}) {
    const Scenario scenario = ThroughTheDivider(type);
    for (const std::string name : {"social_force", "constant_velocity_goal"}) {
      SCOPED_TRACE(std::string(LayoutName(type)) + " " + name);
      std::unique_ptr<Planner> planner;
      if (name == "social_force") {
        planner = std::make_unique<SocialForcePlanner>();
      } else {
        ConstantVelocityOptions options;
        options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
        planner = std::make_unique<ConstantVelocityPlanner>(options);
      }
      const std::string out = TempDir(std::string(LayoutName(type)) + "_" + name);
      const EpisodeResult result = RunEpisode(scenario, *planner, EpisodeConfig(), out);
      ASSERT_FALSE(result.failed) << result.failure;
      EXPECT_TRUE(result.robots[0].reached)
          << "ends " << result.robots[0].final_goal_distance << " m short";
      EXPECT_EQ(result.robots[0].contacts_wall, 0);
      const std::vector<nlohmann::json> log = ReadJsonLines(out + "/log.jsonl");
      ASSERT_FALSE(log.empty());
      const nlohmann::json& routes = log[0].at("routes");
      ASSERT_EQ(routes.size(), 1u);
      EXPECT_GE(routes[0].size(), 3u) << "the divider blocks the straight line";
      EXPECT_EQ(routes[0].front(), nlohmann::json::array({-7.0, -3.0}));
      EXPECT_EQ(routes[0].back(), nlohmann::json::array({7.0, -3.0}));
    }
  }
}

// The shipped doorway and bottleneck examples, solved by Social Force as it is by default: the
// two robots of the doorway come to its 1.2 m door from opposite sides; the one farther from it
// waits short of the mouth (one_lane_passage.h) while the other passes, and both arrive without an
// at-fault contact. With the stalled robots' yielding instead (an option) both arrive too; with
// neither they meet face to face in the door, where the forces balance, until their limits.
TEST(RoutesEpisodeTest, SocialForceSolvesTheDoorwayAndBottleneckExamples) {
  struct Variant {
    const char* name;
    double passage_width;
    double yield_range;
  };
  for (const std::string name : {"doorway", "bottleneck"}) {
    const Scenario scenario =
        LoadScenario(std::string(SAGE_SOURCE_DIR) + "/scenarios/" + name + ".json");
    for (const Variant& v : {Variant{"default", SocialForcePlannerOptions{}.passage.width, 0.0},
                             Variant{"yielding", 0.0, 2.0}, Variant{"neither", 0.0, 0.0}}) {
      SCOPED_TRACE(name + " " + v.name);
      SocialForcePlannerOptions options;
      options.passage.width = v.passage_width;
      options.yield_range = v.yield_range;
      SocialForcePlanner planner(options);
      const EpisodeResult result =
          RunEpisode(scenario, planner, EpisodeConfig(), TempDir("example_" + name));
      ASSERT_FALSE(result.failed) << result.failure;
      int successes = 0;
      for (const RobotMetrics& robot : result.robots) successes += robot.success() ? 1 : 0;
      if (v.passage_width > 0.0 || v.yield_range > 0.0) {
        EXPECT_EQ(successes, static_cast<int>(result.robots.size()));
      } else if (name == "doorway") {
        EXPECT_EQ(successes, 0) << "the door deadlocks without turns or yielding";
      }
    }
  }
}

TEST(RoutesEpisodeTest, AnUnreachableGoalFailsBeforeAnythingIsWritten) {
  Scenario scenario = LoadScenario(std::string(SAGE_SOURCE_DIR) + "/scenarios/bottleneck.json");
  scenario.layout.passage_width = 0.8;  // narrower than the robot with its margin
  SocialForcePlanner planner;
  const std::string out = TempDir("unreachable");
  std::filesystem::remove_all(out);
  try {
    RunEpisode(scenario, planner, EpisodeConfig(), out);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("robots[0] (r0): no route from (-7, -2)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace sage
