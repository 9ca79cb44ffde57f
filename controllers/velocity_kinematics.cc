#include "controllers/velocity_kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sage {
namespace {

constexpr double kPi = 3.14159265358979323846;

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ComputeVelocityKinematics: " + what);
}

}  // namespace

double WrapAngle(double angle) {
  const double wrapped = std::atan2(std::sin(angle), std::cos(angle));
  // atan2 returns -pi for angles just below -pi (and for -0.0 / -1); the
  // contract is (-pi, pi].
  return wrapped <= -kPi ? wrapped + 2.0 * kPi : wrapped;
}

VelocityKinematics ComputeVelocityKinematics(const std::vector<Eigen::Vector2d>& velocities,
                                             double theta0, double dt) {
  Require(std::isfinite(dt) && dt > 0.0, "dt must be positive and finite");
  Require(std::isfinite(theta0), "theta0 is not finite");
  VelocityKinematics k;
  const size_t n = velocities.size();
  k.heading.resize(n);
  k.speed.resize(n);
  k.lateral.resize(n);
  k.yaw_rate.resize(n);
  double previous = theta0;
  for (size_t t = 0; t < n; ++t) {
    const Eigen::Vector2d& v = velocities[t];
    if (!v.allFinite()) {
      std::ostringstream what;
      what << "velocities[" << t << "] is not finite";
      Require(false, what.str());
    }
    const double theta = WrapAngle(std::atan2(v.y(), v.x() + kHeadingEpsilon));
    k.heading[t] = theta;
    k.speed[t] = v.norm();
    k.lateral[t] = -v.x() * std::sin(previous) + v.y() * std::cos(previous);
    // omega^1 = 0 by the paper's convention: theta^0 is an estimate from
    // observed positions and is not charged to the plan.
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
