// Builds the MuJoCo MJCF scene of a scenario with tinyxml2: floor, arena walls, differential-drive
// robots, kinematic entities, goal markers and cameras. Names follow mjcf/scene_names.h.
#pragma once

#include <Eigen/Core>
#include <string>

#include "world/roles.h"
#include "world/scenario.h"

namespace sage {

struct SceneBuildOptions {
  // <visual><global offwidth offheight>: MuJoCo 2.2.2 sizes the offscreen (EGL recording)
  // framebuffer from the model, so the recording resolution must be set here.
  int offscreen_width = 1280;
  int offscreen_height = 720;
  bool goal_markers = true;  // visual-only sites "robot<i>_goal" at the goals
};

// Throws ScenarioError for a scenario whose layout or robot model cannot be built and
// std::invalid_argument for bad options. Deterministic: the same input gives the same text.
std::string BuildSceneMjcf(const Scenario& scenario, const SceneBuildOptions& options = {});
// Writes BuildSceneMjcf's text to `path` atomically.
void WriteSceneMjcf(const Scenario& scenario, const std::string& path,
                    const SceneBuildOptions& options = {});

// One robot ("robot0" at the origin) on a floor: the model of mjcf/robot.xml, for MuJoCo's viewer.
std::string BuildRobotMjcf(const RobotModelSpec& spec, const SceneBuildOptions& options = {});

// Where an entity stands at t = 0 (its initial mocap pose): the behaviour's start when it has a
// behaviour (the harness then simulates it), else its trajectory at t = 0; facing its initial
// direction of motion (yaw 0 when it never moves).
struct EntityPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;
};
EntityPose EntityInitialPose(const EntitySpec& entity);

// Rendered and collision height of an entity of this role (m): PHA 1.7, HNAA 1.5, SSAA 1.5.
double EntityHeight(Role role);

}  // namespace sage
