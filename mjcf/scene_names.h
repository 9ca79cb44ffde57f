// The naming convention and collision bits of the MJCF scenes written by mjcf/scene_builder.h; the
// harness, the recorder and the tests find bodies, joints, geoms and actuators through these.
#pragma once

#include <string>

namespace sage {

enum class WheelSide { kLeft, kRight };  // left is +y in the robot frame

// Robot i (index into Scenario::robots).
inline std::string RobotBodyName(int i) { return "robot" + std::to_string(i); }
inline std::string RobotRootJointName(int i) { return RobotBodyName(i) + "_root"; }
inline std::string RobotChassisGeomName(int i) { return RobotBodyName(i) + "_chassis"; }
inline std::string RobotWheelBodyName(int i, WheelSide side) {
  return RobotBodyName(i) + (side == WheelSide::kLeft ? "_left_wheel" : "_right_wheel");
}
inline std::string RobotWheelJointName(int i, WheelSide side) {
  return RobotWheelBodyName(i, side) + "_joint";
}
inline std::string RobotWheelGeomName(int i, WheelSide side) {
  return RobotWheelBodyName(i, side) + "_geom";
}
inline std::string RobotMotorName(int i, WheelSide side) {
  return RobotBodyName(i) + (side == WheelSide::kLeft ? "_left_motor" : "_right_motor");
}
// The box a tyre collides with robots, entities and walls as (its cylinder's bounding box, fixed
// to the chassis: the same outline seen from above, and box-box contacts are analytic).
inline std::string RobotTyreBoxGeomName(int i, WheelSide side) {
  return RobotBodyName(i) + (side == WheelSide::kLeft ? "_left_tyre_box" : "_right_tyre_box");
}
inline std::string RobotCasterGeomName(int i, bool front) {
  return RobotBodyName(i) + (front ? "_caster_front" : "_caster_back");
}
// Visual-only disc on the chassis top, in the same colour as the robot's goal marker.
inline std::string RobotMarkerGeomName(int i) { return RobotBodyName(i) + "_marker"; }
inline std::string RobotGoalSiteName(int i) { return RobotBodyName(i) + "_goal"; }
inline std::string RobotChaseCameraName(int i) { return RobotBodyName(i) + "_chase"; }

// Entity k (index into Scenario::entities): a mocap body with one geom.
inline std::string EntityBodyName(int k) { return "entity" + std::to_string(k); }
inline std::string EntityGeomName(int k) { return EntityBodyName(k) + "_geom"; }

// Obstacle n (index into Layout::obstacles, the arena boundary first): "wall<n>".
inline constexpr char kWallGeomPrefix[] = "wall";
inline std::string WallGeomName(int n) { return kWallGeomPrefix + std::to_string(n); }

inline constexpr char kFloorGeomName[] = "floor";
inline constexpr char kOverviewCameraName[] = "overview";
// <custom><numeric> entries for humans; the harness reads the model geometry itself.
inline constexpr char kWheelRadiusNumericName[] = "robot_wheel_radius";
inline constexpr char kTrackWidthNumericName[] = "robot_track_width";

// contype/conaffinity bits. MuJoCo collides two geoms when (contype_a & conaffinity_b) or
// (contype_b & conaffinity_a) is non-zero, so: a robot's chassis and tyre boxes collide with
// other robots', entities and walls; the tyres and the casters touch the floor only; entities
// (kinematic mocap bodies), walls and the floor touch nothing else. Scenes list exactly these
// pairs as <contact><pair> and collide only them (option collision="predefined"), which spares
// MuJoCo's broad phase the entities' pairs; the bits say the same for anyone who switches
// collision back to "all".
inline constexpr int kRobotContype = 1;  // chassis and tyre boxes
inline constexpr int kEntityContype = 2;
inline constexpr int kStaticContype = 4;  // walls
inline constexpr int kFloorContype = 8;
inline constexpr int kRobotConaffinity = kRobotContype | kEntityContype | kStaticContype;
inline constexpr int kRobotFloorContype = 0;  // tyres and casters
inline constexpr int kRobotFloorConaffinity = kFloorContype;
inline constexpr int kEntityConaffinity = 0;
inline constexpr int kStaticConaffinity = 0;
// Geom group of collision-only geoms (the tyre boxes): hidden by
// MuJoCo's default visualisation, which shows groups 0-2.
inline constexpr int kCollisionOnlyGroup = 3;

}  // namespace sage
