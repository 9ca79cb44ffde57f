// The state of one control tick as the monitors, metrics, logs and recorder read it: measured
// robot motion, entity states and the contacts MuJoCo reported since the previous tick.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controllers/diff_drive_tracker.h"
#include "controllers/pose2.h"
#include "harness/entity_driver.h"
#include "harness/scene_index.h"

namespace sage {

struct RobotTickState {
  Pose2 pose;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // world frame (m/s)
  double forward = 0.0;                                // body-frame forward speed (m/s)
  double lateral = 0.0;                                // body-frame lateral (slip) speed (m/s)
  double yaw_rate = 0.0;                               // rad/s
  double left_wheel = 0.0;                             // measured wheel speeds (rad/s)
  double right_wheel = 0.0;
  double goal_distance = 0.0;
  bool reached = false;    // within d_goal of the goal at some tick so far
  TrackerCommand command;  // what the controller asked for at this tick
  // The collision monitor's factor on the tracker's forward speed (1: not slowed or no monitor);
  // command.v is after it.
  double speed_scale = 1.0;
  bool slowed_for_wall = false;  // what it slowed for: a wall, else a body
};

// A robot touching something, with the deepest penetration seen since the previous tick.
struct ContactHit {
  int robot = -1;
  GeomOwner other = GeomOwner::kOther;  // kRobot, kEntity or kWall
  int other_index = -1;
  double penetration = 0.0;  // m, positive when overlapping
  // Unit floor-plane direction from the robot into the other body at the deepest contact (the
  // contact normal's xy part); zero where the normal is vertical.
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
};

struct TickSnapshot {
  double time = 0.0;
  std::vector<RobotTickState> robots;
  const std::vector<EntityState>* entities = nullptr;
  std::vector<ContactHit> contacts;
};

}  // namespace sage
