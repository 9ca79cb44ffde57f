// Geometry and limits of a differential-drive base, and the exact map between
// body velocities (v, omega) and wheel speeds. The harness reads the parameters
// from the MuJoCo model.
#pragma once

namespace sage {

// Physical parameters of the base. The zero defaults mean "unset" and are
// rejected by ValidateDiffDriveParams (and so by DiffDriveTracker): the values
// must come from the robot model actually simulated (the harness reads them
// from the MuJoCo model), never from constants duplicated here.
struct DiffDriveParams {
  double wheel_radius = 0.0;     // r (m)
  double track_width = 0.0;      // b, between the wheel contact points (m)
  double wheel_max_speed = 0.0;  // |wheel speed| limit of the actuator (rad/s)
};

// Throws std::invalid_argument naming the field unless every field is positive
// and finite.
void ValidateDiffDriveParams(const DiffDriveParams& params);

// Wheel angular speeds (rad/s); positive drives the robot forward.
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};

// left = (v - omega b / 2) / r, right = (v + omega b / 2) / r.
WheelSpeeds WheelSpeedsFromBody(double v, double omega, const DiffDriveParams& params);

struct BodyVelocity {
  double v = 0.0;      // forward speed (m/s)
  double omega = 0.0;  // yaw rate (rad/s), counter-clockwise positive
};

// The inverse: v = r (right + left) / 2, omega = r (right - left) / b.
BodyVelocity BodyFromWheelSpeeds(const WheelSpeeds& wheels, const DiffDriveParams& params);

}  // namespace sage
