// The expert that drives robots in generated episodes (their ground-truth futures): the social
// force with robot parameters proposes a velocity, a unicycle projection makes it feasible.
#pragma once

#include <Eigen/Core>

#include "world/scenario.h"

namespace sage {

// Every decision period the social force proposes a velocity; the projection turns it into a
// (v, omega) command held for the period, so the robot moves on circular arcs with zero lateral
// slip. The limits are chosen so that the recorded 0.4 s chords satisfy SPEC section 3 exactly
// (speed, chord-based lateral velocity and yaw rate), with a safety factor:
//  * consecutive chord headings differ by (omega_prev + omega) * period / 2, so |omega| <=
//    omega_max keeps the measured yaw rate within omega_max;
//  * the measured lateral velocity is |v_chord| sin(heading change) <= v sin(...), so the
//    speed is lowered before a sharp turn and the turn is limited at speed;
//  * a moving robot never goes below min_speed (no turning in place: a zero chord has no
//    heading), and stops for good once within arrive_radius of its goal;
//  * speed and yaw-rate changes stay within the robot model's acceleration limits (the ones the
//    harness's tracker enforces), so the futures a model learns are ones the robot can drive.
struct UnicycleExpertParams {
  double period = 0.4;        // decision period = the recording step (s)
  double heading_time = 1.0;  // the heading error is corrected at error / heading_time (s)
  double v_max = 3.0;         // speed limit (m/s)
  double omega_max = 1.2;     // yaw-rate limit (rad/s)
  double v_lat_max = 0.15;    // lateral-velocity limit of SPEC section 3 (m/s)
  double safety = 0.9;        // keep within this fraction of each limit
  double accel = 1.0;         // speed increase per second (m/s^2), a comfortable start
  // Speed decrease and yaw-rate change per second (m/s^2, rad/s^2), within `safety` of each.
  double decel = RobotModelSpec{}.linear_acceleration_max;
  double angular_accel = RobotModelSpec{}.angular_acceleration_max;
  double min_speed = 0.1;      // while not arrived (m/s)
  double arrive_radius = 0.2;  // stop for good within this distance of the goal (m)
};

struct UnicycleState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double speed = 0.0;  // forward speed of the current command
  double omega = 0.0;  // yaw rate of the current command
  bool arrived = false;

  Eigen::Vector2d Velocity() const;
};

struct UnicycleCommand {
  double v = 0.0;
  double omega = 0.0;
};

// The feasible command closest in spirit to `desired_velocity` (world frame): turn towards it at
// a bounded rate, slow down for sharp turns, bounded acceleration. Marks the state arrived.
UnicycleCommand ProjectToUnicycle(UnicycleState& state, const Eigen::Vector2d& desired_velocity,
                                  const Eigen::Vector2d& goal, const UnicycleExpertParams& params);

// The state after holding `command` for `elapsed` seconds (exact arc integration).
UnicycleState AdvanceUnicycle(const UnicycleState& state, const UnicycleCommand& command,
                              double elapsed);

}  // namespace sage
