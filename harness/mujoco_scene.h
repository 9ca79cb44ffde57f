// A scenario's scene in MuJoCo: writes and loads its MJCF, places the robots and the kinematic
// entities, steps the physics, and reads the robots' measured motion and writes their wheel
// targets. All of the episode's MuJoCo I/O goes through here.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "controllers/diff_drive.h"
#include "harness/mujoco_handles.h"
#include "harness/scene_index.h"
#include "harness/tick_snapshot.h"
#include "mjcf/scene_builder.h"
#include "world/scenario.h"

namespace sage {

class MujocoScene {
 public:
  // Writes the scene to scene_path, loads it with the given physics step and puts every robot at
  // its start pose. Throws HarnessError / ScenarioError for a scene that cannot be built.
  MujocoScene(const Scenario& scenario, const std::string& scene_path,
              const SceneBuildOptions& build, double physics_dt);

  // Moves entity k's mocap body (its height stays the model's).
  void PlaceEntity(int k, const Eigen::Vector2d& position, double heading);
  void Forward();
  void Step();

  // Measured pose and motion of every robot; `reached` latches once within d_goal of its goal.
  void ReadRobots(const Scenario& scenario, std::vector<RobotTickState>& robots) const;
  void SetWheelTargets(int robot, const WheelSpeeds& wheels);

  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }
  const SceneIndex& index() const { return index_; }

 private:
  MjModelPtr model_;
  MjDataPtr data_;
  SceneIndex index_;
  std::vector<double> entity_z_;
  std::vector<double> entity_heading_;  // of the quaternion last written; NaN before the first
};

}  // namespace sage
