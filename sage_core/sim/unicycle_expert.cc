#include "sage_core/sim/unicycle_expert.h"

#include <algorithm>
#include <cmath>

namespace sage {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

double Wrap(double angle) { return std::atan2(std::sin(angle), std::cos(angle)); }

}  // namespace

Eigen::Vector2d UnicycleState::Velocity() const {
  return speed * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

UnicycleCommand ProjectToUnicycle(UnicycleState& state, const Eigen::Vector2d& desired_velocity,
                                  const Eigen::Vector2d& goal, const UnicycleExpertParams& params) {
  if (!state.arrived && (goal - state.position).norm() <= params.arrive_radius) {
    state.arrived = true;
  }
  if (state.arrived) return {0.0, 0.0};

  const double h = params.period;
  const double omega_cap = params.safety * params.omega_max;
  const double lateral_cap = params.safety * params.v_lat_max;
  const double speed_cap = params.safety * params.v_max;

  const double desired_speed = desired_velocity.norm();
  const double error =
      desired_speed > 1e-9
          ? Wrap(std::atan2(desired_velocity.y(), desired_velocity.x()) - state.yaw)
          : 0.0;
  double omega = std::clamp(error / std::max(params.heading_time, h), -omega_cap, omega_cap);

  // Forward speed: the desired velocity's component along the heading, within the acceleration
  // bounds; a moving robot never stops short of its goal (no zero chords, no turning in place).
  const double lowest = std::max(params.min_speed, state.speed - params.safety * params.decel * h);
  double v = desired_speed * std::max(std::cos(error), 0.0);
  v = std::min(v, state.speed + params.accel * h);
  v = std::clamp(v, std::min(lowest, speed_cap), speed_cap);

  // The measured lateral velocity is at most v sin(|chord heading change|), with the change
  // (omega_prev + omega) h / 2: slow down for the turn as far as braking allows ...
  const double change = std::min(std::abs(0.5 * h * (state.omega + omega)), kHalfPi);
  if (v * std::sin(change) > lateral_cap) {
    v = std::max(lateral_cap / std::sin(change), std::min(lowest, v));
  }
  // ... and turn no faster than the remaining lateral budget allows. omega = -omega_prev is in
  // both ranges, so the intersection is never empty.
  // The yaw rate changes within the angular acceleration limit; where that and the lateral
  // budget disagree (rare: the speed was already lowered for the turn), the lateral budget wins,
  // because the recorded futures must satisfy SPEC section 3 exactly.
  const double allowed = v > lateral_cap ? std::asin(lateral_cap / v) : kHalfPi;
  const double lateral_lo = -2.0 * allowed / h - state.omega;
  const double lateral_hi = 2.0 * allowed / h - state.omega;
  const double turn_step = params.safety * params.angular_accel * h;
  const double accel_lo = state.omega - turn_step;
  const double accel_hi = state.omega + turn_step;
  if (std::max(lateral_lo, accel_lo) <= std::min(lateral_hi, accel_hi)) {
    omega = std::clamp(omega, std::max(lateral_lo, accel_lo), std::min(lateral_hi, accel_hi));
  } else {
    omega = std::clamp(omega, lateral_lo, lateral_hi);
  }
  omega = std::clamp(omega, -omega_cap, omega_cap);
  return {v, omega};
}

UnicycleState AdvanceUnicycle(const UnicycleState& state, const UnicycleCommand& command,
                              double elapsed) {
  UnicycleState next = state;
  next.speed = command.v;
  next.omega = command.omega;
  const double yaw_end = state.yaw + command.omega * elapsed;
  if (std::abs(command.omega) < 1e-9) {
    next.position +=
        command.v * elapsed * Eigen::Vector2d(std::cos(state.yaw), std::sin(state.yaw));
  } else {
    const double radius = command.v / command.omega;
    next.position += radius * Eigen::Vector2d(std::sin(yaw_end) - std::sin(state.yaw),
                                              std::cos(state.yaw) - std::cos(yaw_end));
  }
  next.yaw = Wrap(yaw_end);
  return next;
}

}  // namespace sage
