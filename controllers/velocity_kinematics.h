// Kinematic quantities of a planned velocity sequence (SPEC section 3, paper
// Sec. III-C): heading, speed, lateral velocity against the previous heading
// and yaw rate, with limit checks.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "world/heading.h"

namespace sage {

struct KinematicLimits {
  double v_max = 3.0;
  double v_lat_max = 0.15;
  double omega_max = 1.2;
};

struct VelocityKinematics {
  std::vector<double> heading;   // theta^t = atan2(v_y, v_x + eps), t = 1..T
  std::vector<double> speed;     // |v^t|
  std::vector<double> lateral;   // v_lat^t = -v_x sin(theta^{t-1}) + v_y cos(theta^{t-1})
  std::vector<double> yaw_rate;  // omega^1 = 0, omega^t = wrap(theta^t - theta^{t-1}) / dt
};

// Throws std::invalid_argument (one line naming the argument) if dt <= 0 or an
// input is not finite. T = velocities.size() may be any length, including zero.
VelocityKinematics ComputeVelocityKinematics(const std::vector<Eigen::Vector2d>& velocities,
                                             double theta0, double dt);

struct KinematicViolationCounts {
  int steps = 0;
  int speed = 0;     // steps with |v| > v_max
  int lateral = 0;   // steps with |v_lat| > v_lat_max
  int yaw_rate = 0;  // steps with |omega| > omega_max
  double max_speed = 0.0;
  double max_lateral = 0.0;
  double max_yaw_rate = 0.0;
  bool feasible() const { return speed == 0 && lateral == 0 && yaw_rate == 0; }
};

KinematicViolationCounts CountKinematicViolations(const VelocityKinematics& kinematics,
                                                  const KinematicLimits& limits);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace sage
