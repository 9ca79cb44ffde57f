#include "controllers/velocity_kinematics.h"

#include <algorithm>
#include <cmath>

namespace sage {

double WrapAngle(double angle) { return std::atan2(std::sin(angle), std::cos(angle)); }

VelocityKinematics ComputeVelocityKinematics(const std::vector<Eigen::Vector2d>& velocities,
                                             double theta0, double dt) {
  VelocityKinematics k;
  const size_t n = velocities.size();
  k.heading.resize(n);
  k.speed.resize(n);
  k.lateral.resize(n);
  k.yaw_rate.resize(n);
  double previous = theta0;
  for (size_t t = 0; t < n; ++t) {
    const Eigen::Vector2d& v = velocities[t];
    const double theta = std::atan2(v.y(), v.x() + kHeadingEpsilon);
    k.heading[t] = theta;
    k.speed[t] = v.norm();
    k.lateral[t] = -v.x() * std::sin(previous) + v.y() * std::cos(previous);
    k.yaw_rate[t] = t == 0 ? 0.0 : WrapAngle(theta - previous) / dt;
    previous = theta;
  }
  return k;
}

KinematicViolationCounts CountKinematicViolations(const VelocityKinematics& k,
                                                  const KinematicLimits& limits) {
  KinematicViolationCounts c;
  c.steps = static_cast<int>(k.speed.size());
  for (size_t t = 0; t < k.speed.size(); ++t) {
    const double lat = std::abs(k.lateral[t]);
    const double yaw = std::abs(k.yaw_rate[t]);
    c.speed += k.speed[t] > limits.v_max;
    c.lateral += lat > limits.v_lat_max;
    c.yaw_rate += yaw > limits.omega_max;
    c.max_speed = std::max(c.max_speed, k.speed[t]);
    c.max_lateral = std::max(c.max_lateral, lat);
    c.max_yaw_rate = std::max(c.max_yaw_rate, yaw);
  }
  return c;
}

}  // namespace sage
