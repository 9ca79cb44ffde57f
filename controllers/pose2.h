// A planar pose (position and yaw) in the world frame, the currency between the
// harness's state estimate, the reference trajectory and the tracking
// controller.
#pragma once

#include <Eigen/Core>

namespace sage {

struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, world frame
  double yaw = 0.0;  // rad, counter-clockwise from the world x axis
};

}  // namespace sage
