// Helpers shared by the mjcf tests: a scratch folder, field-by-field scenario comparison, and
// loading MJCF text into MuJoCo through a temporary file.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "world/scenario.h"

namespace sage::testing {

// A fresh folder under the test temp dir, removed with its contents on destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = ::testing::TempDir() + "sage_mjcf_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads MJCF text with mj_loadXML from a temporary file; fails the test with MuJoCo's error.
inline ModelPtr LoadMjcf(const std::string& xml) {
  ScratchDir dir;
  const std::string path = dir.File("scene.xml");
  WriteText(path, xml);
  char error[1000] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_NE(model, nullptr) << "mj_loadXML: " << error;
  return model;
}

inline int Id(const mjModel* m, mjtObj type, const std::string& name) {
  return mj_name2id(m, type, name.c_str());
}

inline void ExpectSameTrajectory(const TimedTrajectory& a, const TimedTrajectory& b) {
  EXPECT_EQ(a.t0, b.t0);
  EXPECT_EQ(a.dt, b.dt);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]) << i;
}

// Exact equality of every field (doubles compared bit for bit through ==).
inline void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.profile.name, b.profile.name);
  EXPECT_EQ(a.profile.d_safe, b.profile.d_safe);
  EXPECT_EQ(a.profile.v_max, b.profile.v_max);
  EXPECT_EQ(a.profile.d_goal, b.profile.d_goal);
  EXPECT_EQ(a.profile.v_lat_max, b.profile.v_lat_max);
  EXPECT_EQ(a.profile.omega_max, b.profile.omega_max);
  EXPECT_EQ(a.profile.personal_radius, b.profile.personal_radius);
  EXPECT_EQ(a.profile.w_r2r, b.profile.w_r2r);
  EXPECT_EQ(a.layout.type, b.layout.type);
  EXPECT_EQ(a.layout.size, b.layout.size);
  EXPECT_EQ(a.layout.passage_width, b.layout.passage_width);
  EXPECT_EQ(a.layout.island_radius, b.layout.island_radius);
  const RobotModelSpec &ma = a.robot_model, &mb = b.robot_model;
  EXPECT_EQ(ma.wheel_radius, mb.wheel_radius);
  EXPECT_EQ(ma.track_width, mb.track_width);
  EXPECT_EQ(ma.chassis_mass, mb.chassis_mass);
  EXPECT_EQ(ma.wheel_max_speed, mb.wheel_max_speed);
  EXPECT_EQ(ma.wheel_max_torque, mb.wheel_max_torque);
  EXPECT_EQ(ma.wheel_width, mb.wheel_width);
  EXPECT_EQ(ma.wheel_mass, mb.wheel_mass);
  EXPECT_EQ(ma.wheel_friction, mb.wheel_friction);
  EXPECT_EQ(ma.wheel_kv, mb.wheel_kv);
  EXPECT_EQ(ma.wheel_armature, mb.wheel_armature);
  EXPECT_EQ(ma.chassis_height, mb.chassis_height);
  EXPECT_EQ(ma.ground_clearance, mb.ground_clearance);
  EXPECT_EQ(ma.caster_radius, mb.caster_radius);
  EXPECT_EQ(ma.caster_mass, mb.caster_mass);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (size_t i = 0; i < a.robots.size(); ++i) {
    SCOPED_TRACE("robot " + std::to_string(i));
    EXPECT_EQ(a.robots[i].name, b.robots[i].name);
    EXPECT_EQ(a.robots[i].start, b.robots[i].start);
    EXPECT_EQ(a.robots[i].yaw, b.robots[i].yaw);
    EXPECT_EQ(a.robots[i].goal, b.robots[i].goal);
    EXPECT_EQ(a.robots[i].waypoints, b.robots[i].waypoints);
    ASSERT_EQ(a.robots[i].expert.has_value(), b.robots[i].expert.has_value());
    if (a.robots[i].expert) ExpectSameTrajectory(*a.robots[i].expert, *b.robots[i].expert);
  }
  ASSERT_EQ(a.entities.size(), b.entities.size());
  for (size_t k = 0; k < a.entities.size(); ++k) {
    SCOPED_TRACE("entity " + std::to_string(k));
    const EntitySpec &ea = a.entities[k], &eb = b.entities[k];
    EXPECT_EQ(ea.name, eb.name);
    EXPECT_EQ(ea.role, eb.role);
    EXPECT_EQ(ea.geometry, eb.geometry);
    ASSERT_EQ(ea.trajectory.has_value(), eb.trajectory.has_value());
    if (ea.trajectory) ExpectSameTrajectory(*ea.trajectory, *eb.trajectory);
    ASSERT_EQ(ea.behaviour.has_value(), eb.behaviour.has_value());
    if (ea.behaviour) {
      EXPECT_EQ(ea.behaviour->start, eb.behaviour->start);
      ASSERT_EQ(ea.behaviour->waypoints.size(), eb.behaviour->waypoints.size());
      for (size_t w = 0; w < ea.behaviour->waypoints.size(); ++w) {
        EXPECT_EQ(ea.behaviour->waypoints[w], eb.behaviour->waypoints[w]);
      }
      EXPECT_EQ(ea.behaviour->desired_speed, eb.behaviour->desired_speed);
      EXPECT_EQ(ea.behaviour->start_time, eb.behaviour->start_time);
      EXPECT_EQ(ea.behaviour->loop, eb.behaviour->loop);
    }
  }
}

}  // namespace sage::testing
