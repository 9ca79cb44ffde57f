// Resolves the names the scene builder writes (robot<i>, entity<k>, wall<n>, floor) into MuJoCo
// ids once, and classifies every geom, so that the loop and the monitors index arrays directly.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "controllers/diff_drive.h"

namespace sage {

enum class GeomOwner { kOther, kRobot, kEntity, kWall, kFloor };

struct GeomClass {
  GeomOwner owner = GeomOwner::kOther;
  int index = -1;  // robot or entity index; wall number
};

struct RobotIds {
  int body = -1;
  int qpos = -1;  // address of the freejoint's 7 qpos (x y z qw qx qy qz)
  int qvel = -1;  // address of its 6 qvel (world linear, body-frame angular)
  int left_actuator = -1;
  int right_actuator = -1;
  int left_wheel_qvel = -1;
  int right_wheel_qvel = -1;
  DiffDriveParams drive;  // read from the model geometry, not from the scenario
};

struct SceneIndex {
  std::vector<RobotIds> robots;
  std::vector<int> entity_mocap;  // mocap id of entity k
  std::vector<GeomClass> geoms;   // indexed by geom id
};

// Throws HarnessError naming the missing element when the model does not follow the convention.
SceneIndex IndexScene(const mjModel& model, int num_robots, int num_entities);

}  // namespace sage
