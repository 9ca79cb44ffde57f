// The differential-drive robot model's validation and derived dimensions (chassis box, casters,
// mass), shared by the scenario parser, the MJCF scene builder and the tests.
#pragma once

#include <Eigen/Core>

#include "world/scenario.h"

namespace sage {

// Physics step of every scene (500 Hz, SPEC section 8); the wheel servo must be stable at it.
inline constexpr double kPhysicsTimestep = 0.002;

// Dimensions in the robot body frame, whose origin is the wheel axle midpoint (x forward, z up;
// the axle is wheel_radius above the floor).
struct RobotModelGeometry {
  Eigen::Vector3d chassis_half_size;  // box half extents
  double chassis_center_z = 0.0;      // box centre height above the axle
  double caster_x = 0.0;              // casters at (+-caster_x, 0, caster_z)
  double caster_z = 0.0;
  double wheel_gap = 0.0;   // clearance between a tyre and the chassis side
  double total_mass = 0.0;  // chassis, wheels and casters (kg)
};

// Throws std::invalid_argument("<field>: <what>") for a model that cannot be built, that does not
// fit the robot role's 0.6 x 0.5 m footprint, or whose wheel servo would be numerically unstable.
void ValidateRobotModel(const RobotModelSpec& spec);

RobotModelGeometry RobotGeometryOf(const RobotModelSpec& spec);

}  // namespace sage
