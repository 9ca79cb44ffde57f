// Test fixture: an exact kinematic differential-drive robot driven by
// DiffDriveTracker at 50 Hz, written independently of the library's own
// wheel-speed conversions.
#pragma once

#include <cmath>
#include <vector>

#include "controllers/diff_drive_tracker.h"
#include "controllers/pose2.h"

namespace sage::testing {

// The robot the harness simulates (mjcf RobotModelSpec defaults).
inline DiffDriveParams TestRobot() {
  return {/*wheel_radius=*/0.10, /*track_width=*/0.44,
          /*wheel_max_speed=*/32.0};
}

// Holds the wheel speeds for dt and integrates the unicycle exactly: a circular
// arc of radius v / omega, or a straight line when omega = 0.
inline Pose2 DriveExactly(const Pose2& pose, double left, double right,
                          const DiffDriveParams& robot, double dt) {
  const double v = robot.wheel_radius * (left + right) / 2.0;
  const double omega = robot.wheel_radius * (right - left) / robot.track_width;
  Pose2 next = pose;
  next.yaw = pose.yaw + omega * dt;
  if (std::abs(omega) < 1e-12) {
    next.position += v * dt * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
  } else {
    next.position += (v / omega) * Eigen::Vector2d(std::sin(next.yaw) - std::sin(pose.yaw),
                                                   std::cos(pose.yaw) - std::cos(next.yaw));
  }
  return next;
}

struct ClosedLoopStep {
  double t;
  Pose2 pose;  // measured pose at t, before the command is applied
  TrackerCommand command;
};

// Runs the tracker from `start` at t0 for `duration` seconds, one command every
// control_dt.
inline std::vector<ClosedLoopStep> RunClosedLoop(DiffDriveTracker& tracker, const Pose2& start,
                                                 double t0, double duration,
                                                 double control_dt = 0.02) {
  std::vector<ClosedLoopStep> steps;
  Pose2 pose = start;
  const int n = static_cast<int>(std::lround(duration / control_dt));
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * control_dt;
    const TrackerCommand command = tracker.Compute(pose, t);
    steps.push_back({t, pose, command});
    pose =
        DriveExactly(pose, command.wheels.left, command.wheels.right, tracker.params(), control_dt);
  }
  return steps;
}

}  // namespace sage::testing
