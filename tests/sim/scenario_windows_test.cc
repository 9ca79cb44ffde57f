#include "sage_core/sim/scenario_windows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "sage_core/sim/episode_generator.h"

namespace sage {
namespace {

// Every number of a window in hexadecimal floating point: equal text means equal bits.
std::string Serialise(const std::vector<SceneWindow>& windows) {
  std::ostringstream out;
  out << std::hexfloat;
  auto point = [&](const Eigen::Vector2d& p) { out << p.x() << ',' << p.y() << ';'; };
  for (const SceneWindow& w : windows) {
    const Observation& o = w.observation;
    out << w.source << '|' << w.frame << '|' << o.time << '|' << o.profile.name << '|'
        << o.profile.d_safe << '|' << o.obstacles.size() << '\n';
    for (const Obstacle& b : o.obstacles) {
      point(b.center);
      point(b.half_extents);
      out << b.yaw << ',' << b.radius << '\n';
    }
    for (const RobotObservation& r : o.robots) {
      out << "R" << r.id << ' ' << r.heading << ' ';
      point(r.position);
      point(r.velocity);
      point(r.goal);
      point(r.geometry);
      for (int i = 0; i < kObsSteps; ++i) {
        point(r.history[i]);
        out << r.valid[i];
      }
      out << '\n';
    }
    for (const EntityObservation& e : o.entities) {
      out << "E" << e.id << ' ' << RoleId(e.role) << ' ';
      point(e.geometry);
      for (int i = 0; i < kObsSteps; ++i) {
        point(e.history[i]);
        out << e.valid[i];
      }
      out << '\n';
    }
    for (const FuturePositions& f : w.truth.robot_future) {
      for (const auto& p : f) point(p);
      out << '\n';
    }
    for (size_t i = 0; i < w.truth.entity_future.size(); ++i) {
      for (int t = 0; t < kPredSteps; ++t) {
        point(w.truth.entity_future[i][t]);
        out << w.truth.entity_future_valid[i][t];
      }
      out << '\n';
    }
    for (int id : w.robot_track_ids) out << id << ',';
    out << '\n';
  }
  return out.str();
}

TimedTrajectory Line(double t0, int n, Eigen::Vector2d start, Eigen::Vector2d velocity) {
  TimedTrajectory t;
  t.t0 = t0;
  t.dt = 0.4;
  for (int k = 0; k < n; ++k) t.points.push_back(start + 0.4 * k * velocity);
  return t;
}

Scenario HandMade() {
  Scenario s;
  s.name = "hand";
  s.layout.type = LayoutType::kOpen;
  RobotSpec robot;
  robot.name = "r0";
  robot.start = {-5, 0};
  robot.goal = {8, 3};
  robot.expert = Line(0.0, 22, {-5, 0}, {1.0, 0.5});
  s.robots.push_back(robot);
  EntitySpec near;  // full recording, close to the robot
  near.name = "near";
  near.trajectory = Line(0.0, 22, {-3, 0}, {0.0, 1.0});
  EntitySpec late;  // appears at t = 2.0 s (step 5)
  late.name = "late";
  late.role = Role::kHnaa;
  late.trajectory = Line(2.0, 10, {0, 0}, {1.0, 0.0});
  EntitySpec far;  // full recording, far away
  far.name = "far";
  far.role = Role::kSsaa;
  far.trajectory = Line(0.0, 22, {9, 9}, {-1.0, 0.0});
  EntitySpec walker;  // behaviour only: not recorded, never in a window
  walker.name = "walker";
  SocialForceBehaviour b;
  b.start = {1, 1};
  b.waypoints = {{2, 2}};
  walker.behaviour = b;
  s.entities = {near, late, far, walker};
  return s;
}

TEST(ScenarioWindows, HandMadeScenarioGivesTheExpectedWindows) {
  const Scenario s = HandMade();
  const auto windows = ScenarioWindows(s);
  ASSERT_EQ(windows.size(), 3u);  // t0 = 7, 8, 9 with 22 points
  const SceneWindow& w = windows[0];
  EXPECT_DOUBLE_EQ(w.observation.time, 7 * 0.4);
  ASSERT_EQ(w.observation.robots.size(), 1u);
  const RobotObservation& r = w.observation.robots[0];
  EXPECT_NEAR((r.position - Eigen::Vector2d(-5 + 2.8, 1.4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.velocity - Eigen::Vector2d(1.0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.heading, std::atan2(0.5, 1.0), 1e-6);
  EXPECT_EQ(r.goal, Eigen::Vector2d(8, 3));  // the assigned goal, not the future endpoint
  // The local goal, as the harness gives it: 4.8 m (1 m/s over the 4.8 s horizon) along the
  // straight route beyond the robot's projection onto it, 2.8 (1, 0.5) . (13, 3) / |(13, 3)|.
  ASSERT_TRUE(r.local_goal.has_value());
  EXPECT_NEAR((*r.local_goal - Eigen::Vector2d(2.6422, 1.7636)).norm(), 0.0, 1e-4);
  EXPECT_EQ(r.geometry, Eigen::Vector2d(0.6, 0.5));
  EXPECT_NEAR((w.truth.robot_future[0][11] - Eigen::Vector2d(-5 + 7.6, 3.8)).norm(), 0.0, 1e-12);

  // Three recorded entities, nearest first: near (id 0), late (id 1), far (id 2).
  ASSERT_EQ(w.observation.entities.size(), 3u);
  EXPECT_EQ(w.observation.entities[0].id, 0);
  EXPECT_EQ(w.observation.entities[1].id, 1);
  EXPECT_EQ(w.observation.entities[2].id, 2);
  const EntityObservation& late = w.observation.entities[1];
  EXPECT_EQ(late.role, Role::kHnaa);
  EXPECT_EQ(late.geometry, Eigen::Vector2d(1.8, 0.6));  // role default
  // Steps 0..7 of the window are t = 0 .. 2.8 s; the late entity exists from 2.0 s (index 5).
  for (int i = 0; i < kObsSteps; ++i) EXPECT_EQ(late.valid[i], i >= 5) << i;
  EXPECT_EQ(late.history[0], Eigen::Vector2d(0, 0));  // invalid steps copy the earliest valid
  // Its recording ends at 2.0 + 9 * 0.4 = 5.6 s = step 14: future steps 8..14 valid (t = 1..7).
  for (int t = 0; t < kPredSteps; ++t) EXPECT_EQ(w.truth.entity_future_valid[1][t], t < 7) << t;
  EXPECT_EQ(w.truth.entity_future[1][11], w.truth.entity_future[1][6]);  // held

  ScenarioWindowOptions two;
  two.max_entities = 2;
  const auto limited = ScenarioWindows(s, two);
  ASSERT_EQ(limited[0].observation.entities.size(), 2u);
  EXPECT_EQ(limited[0].observation.entities[1].id, 1);
}

TEST(ScenarioWindows, RobotsWithoutExpertAreAnError) {
  Scenario s = HandMade();
  s.robots[0].expert.reset();
  EXPECT_THROW(ScenarioWindows(s), ScenarioError);
}

TEST(ScenarioWindows, IdenticalFromMemoryAndFromTheScenarioFile) {
  for (EpisodeSet set : {EpisodeSet::kControlled, EpisodeSet::kSocialGym}) {
    EpisodeGeneratorConfig config;
    config.set = set;
    config.seed = 5;
    config.steps = 24;
    const EpisodeGenerator generator(config);
    for (uint64_t index = 0; index < 5; ++index) {
      const Scenario episode = generator.Generate(index);
      const std::filesystem::path path =
          std::filesystem::temp_directory_path() / ("sage_windows_test_" + episode.name + ".json");
      SaveScenario(episode, path.string());
      const Scenario loaded = LoadScenario(path.string());
      std::filesystem::remove(path);
      const auto a = ScenarioWindows(episode);
      const auto b = ScenarioWindows(loaded);
      ASSERT_EQ(a.size(), 5u);  // t0 = 7..11
      EXPECT_EQ(Serialise(a), Serialise(b)) << episode.name;
    }
  }
}

}  // namespace
}  // namespace sage

namespace sage {
namespace {

// Windows from step 0 are what a planner sees at the harness's first planning instants: the
// robots stand at their starts, facing their start yaw, with no history yet.
TEST(ScenarioWindows, EarlyWindowsHaveMaskedHistoriesLikeTheHarnessStart) {
  EpisodeGeneratorConfig config;
  config.seed = 3;
  const Scenario s = EpisodeGenerator(config).Generate(1);  // 20 recorded steps
  ScenarioWindowOptions options;
  EXPECT_EQ(ScenarioWindows(s, options).size(), 1u);  // t0 = 2.8 s only
  options.first_step = 0;
  const std::vector<SceneWindow> windows = ScenarioWindows(s, options);
  ASSERT_EQ(windows.size(), 8u);  // t0 = 0, 0.4, ..., 2.8 s
  const SceneWindow& start = windows[0];
  EXPECT_DOUBLE_EQ(start.observation.time, 0.0);
  for (size_t r = 0; r < s.robots.size(); ++r) {
    const RobotObservation& robot = start.observation.robots[r];
    EXPECT_EQ(robot.position, s.robots[r].start);
    EXPECT_EQ(robot.velocity, Eigen::Vector2d::Zero());
    EXPECT_DOUBLE_EQ(robot.heading, s.robots[r].yaw);
    for (int i = 0; i < kObsSteps; ++i) {
      EXPECT_EQ(robot.valid[i], i == kObsSteps - 1) << i;
      EXPECT_EQ(robot.history[i], s.robots[r].start) << i;
    }
    EXPECT_TRUE(robot.local_goal.has_value());
  }
  // The last of them is the default window, bit for bit.
  options.first_step = kObsSteps - 1;
  EXPECT_EQ(Serialise({windows.back()}), Serialise(ScenarioWindows(s, options)));
  options.first_step = kObsSteps;
  EXPECT_THROW(ScenarioWindows(s, options), ScenarioError);
}

}  // namespace
}  // namespace sage
