#include "controllers/diff_drive_tracker.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "controllers/velocity_kinematics.h"

namespace sage {
namespace {

void RequirePositive(double value, const std::string& field) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream what;
  what << "DiffDriveTracker: " << field << ": must be positive and finite (got " << value << ")";
  throw std::invalid_argument(what.str());
}

}  // namespace

DiffDriveTracker::DiffDriveTracker(const DiffDriveParams& params, const TrackerGains& gains,
                                   const TrackerLimits& limits)
    : params_(params), gains_(gains), limits_(limits) {
  ValidateDiffDriveParams(params);
  RequirePositive(gains.k_x, "TrackerGains.k_x");
  RequirePositive(gains.k_y, "TrackerGains.k_y");
  RequirePositive(gains.k_theta, "TrackerGains.k_theta");
  RequirePositive(limits.v_max, "TrackerLimits.v_max");
  RequirePositive(limits.omega_max, "TrackerLimits.omega_max");
  if (limits.linear_acceleration_max) {
    RequirePositive(*limits.linear_acceleration_max, "TrackerLimits.linear_acceleration_max");
  }
  if (limits.angular_acceleration_max) {
    RequirePositive(*limits.angular_acceleration_max, "TrackerLimits.angular_acceleration_max");
  }
}

void DiffDriveTracker::SetPlan(const Eigen::Vector2d& p0, double theta0,
                               std::vector<Eigen::Vector2d> velocities, double dt, double t_start,
                               const ReferenceOptions& options) {
  plan_.emplace(p0, theta0, std::move(velocities), dt, t_start, options);
}

const ReferenceTrajectory& DiffDriveTracker::plan() const {
  if (!plan_) throw std::logic_error("DiffDriveTracker: no plan set");
  return *plan_;
}

void DiffDriveTracker::SetCurrentVelocity(double t, double v, double omega) {
  if (!std::isfinite(t) || !std::isfinite(v) || !std::isfinite(omega)) {
    throw std::invalid_argument("DiffDriveTracker: SetCurrentVelocity: an argument is not finite");
  }
  previous_ = PreviousCommand{t, v, omega};
}

TrackerCommand DiffDriveTracker::Compute(const Pose2& measured, double t) {
  if (!plan_) throw std::logic_error("DiffDriveTracker: Compute without a plan");
  if (!measured.position.allFinite() || !std::isfinite(measured.yaw) || !std::isfinite(t)) {
    throw std::invalid_argument("DiffDriveTracker: measured pose or time is not finite");
  }
  TrackerCommand c;
  c.reference = plan_->Sample(t);
  const ReferenceSample& ref = c.reference;

  const double cos_yaw = std::cos(measured.yaw);
  const double sin_yaw = std::sin(measured.yaw);
  const Eigen::Vector2d d = ref.pose.position - measured.position;
  c.error.along = cos_yaw * d.x() + sin_yaw * d.y();
  c.error.cross = -sin_yaw * d.x() + cos_yaw * d.y();
  c.error.heading = WrapAngle(ref.pose.yaw - measured.yaw);

  // Kanayama et al. (1990). The heading term is weighted by |v_r| instead of
  // v_r so that the damping stays positive when the reference backs up (v_r <
  // 0); for v_r >= 0 it is the original law. With v_r = 0 only the along-track
  // error is corrected: a robot told to stand still does not pirouette.
  const double v_r = ref.v_ref;
  double v = v_r * std::cos(c.error.heading) + gains_.k_x * c.error.along;
  double omega = ref.omega_ref + v_r * gains_.k_y * c.error.cross +
                 std::abs(v_r) * gains_.k_theta * std::sin(c.error.heading);

  c.saturated = Saturate(v, omega);
  c.acceleration_limited = LimitAcceleration(t, v, omega);
  if (limits_.linear_acceleration_max || limits_.angular_acceleration_max) {
    previous_ = PreviousCommand{t, v, omega};
  }
  c.v = v;
  c.omega = omega;
  c.wheels = WheelSpeedsFromBody(v, omega, params_);
  return c;
}

bool DiffDriveTracker::Saturate(double& v, double& omega) const {
  // Every limit is |linear function of (v, omega)| <= bound, so one common
  // factor fixes them all at once and keeps omega / v, the curvature of the
  // commanded path, and the ratio of the wheel speeds.
  const WheelSpeeds w = WheelSpeedsFromBody(v, omega, params_);
  double scale = 1.0;
  const auto shrink = [&scale](double magnitude, double bound) {
    if (magnitude > bound) scale = std::min(scale, bound / magnitude);
  };
  shrink(std::abs(v), limits_.v_max);
  shrink(std::abs(omega), limits_.omega_max);
  shrink(std::max(std::abs(w.left), std::abs(w.right)), params_.wheel_max_speed);
  if (scale == 1.0) return false;
  v *= scale;
  omega *= scale;
  return true;
}

bool DiffDriveTracker::LimitAcceleration(double t, double& v, double& omega) const {
  if (!previous_ || t < previous_->t) return false;  // first command, or a new run
  const double elapsed = t - previous_->t;
  const double dv = v - previous_->v;
  const double domega = omega - previous_->omega;
  double fraction = 1.0;
  if (limits_.linear_acceleration_max && std::abs(dv) > 0.0) {
    fraction = std::min(fraction, *limits_.linear_acceleration_max * elapsed / std::abs(dv));
  }
  if (limits_.angular_acceleration_max && std::abs(domega) > 0.0) {
    fraction = std::min(fraction, *limits_.angular_acceleration_max * elapsed / std::abs(domega));
  }
  if (fraction >= 1.0) return false;
  // The previous and the new command both satisfy the (convex) velocity and
  // wheel limits, so every point between them does too.
  v = previous_->v + fraction * dv;
  omega = previous_->omega + fraction * domega;
  return true;
}

}  // namespace sage
