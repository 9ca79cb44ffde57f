// Helpers for the harness tests: scenarios built in code, temporary output folders, and reading
// back the JSON-lines logs an episode wrote.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "world/scenario.h"

namespace sage::testing {

inline std::string TempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "sage_harness_tests" /
      (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every line parsed as JSON (a test fails on the first line that does not parse).
inline std::vector<nlohmann::json> ReadJsonLines(const std::string& path) {
  std::vector<nlohmann::json> records;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) records.push_back(nlohmann::json::parse(line));
  return records;
}

// A 20 x 20 m open arena with one robot driving from (-5, 0) to (5, 0).
inline Scenario OpenScenario() {
  Scenario s;
  s.name = "test_open";
  s.seed = 1;
  s.duration = 20.0;
  s.profile = *ProfileByName("sim");
  s.layout.type = LayoutType::kOpen;
  RobotSpec robot;
  robot.name = "r0";
  robot.start = {-5.0, 0.0};
  robot.yaw = 0.0;
  robot.goal = {5.0, 0.0};
  s.robots.push_back(robot);
  return s;
}

// A pedestrian replayed (she does not react) from `start` at `velocity` for `steps` 0.4 s steps.
inline EntitySpec ReplayedPedestrian(const Eigen::Vector2d& start, const Eigen::Vector2d& velocity,
                                     int steps) {
  EntitySpec e;
  e.name = "walker";
  e.role = Role::kPha;
  TimedTrajectory t;
  t.t0 = 0.0;
  t.dt = 0.4;
  for (int k = 0; k <= steps; ++k) t.points.push_back(start + 0.4 * k * velocity);
  e.trajectory = t;
  return e;
}

// A pedestrian walking head-on at the robot of OpenScenario at 1 m/s, from (5, 0).
inline EntitySpec HeadOnPedestrian() { return ReplayedPedestrian({5.0, 0.0}, {-1.0, 0.0}, 40); }

// A pedestrian crossing the path of OpenScenario's robot at x = 0, from y = -5.5 at 1 m/s for
// 24 s: left alone, the robot at 1 m/s meets her there.
inline EntitySpec CrossingPedestrian() { return ReplayedPedestrian({0.0, -5.5}, {0.0, 1.0}, 60); }

}  // namespace sage::testing
