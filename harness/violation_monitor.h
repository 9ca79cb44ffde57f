// Watches every control tick for kinematic, collision and social violations and turns them into
// intervals (onset, end, peak magnitude): one event record per violation, plus running counts.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "harness/tick_snapshot.h"
#include "world/safety_profile.h"

namespace sage {

enum class ViolationKind : int {
  kSpeed = 0,        // executed |v| > v_max
  kLateralSlip,      // |body-frame lateral velocity| > v_lat_max
  kYawRate,          // |yaw rate| > omega_max
  kContactEntity,    // MuJoCo contact between a robot and an entity
  kContactRobot,     // between two robots
  kContactWall,      // between a robot and a wall
  kMarginBreach,     // centre distance < d_safe + r_a + r_b (robot-entity or robot-robot)
  kSocialIntrusion,  // entity inside the robot's forward role ellipse (SPEC section 6)
  kPersonalSpace,    // robot-entity centre distance < personal radius (1.2 m)
};
inline constexpr int kNumViolationKinds = 9;
std::string_view ViolationKindName(ViolationKind kind);

struct ViolationEvent {
  ViolationKind kind = ViolationKind::kSpeed;
  int robot = -1;
  GeomOwner other = GeomOwner::kOther;  // kOther for the robot's own kinematic violations
  int other_index = -1;
  Role other_role = Role::kRobot;  // role of the entity involved, when there is one
  double start = 0.0;
  double end = 0.0;
  double peak = 0.0;  // largest excess over the limit (m/s, rad/s, m) or penetration (m)
};

class ViolationMonitor {
 public:
  using Sink = std::function<void(const ViolationEvent&)>;

  // robot_radius: circumscribed radius of the robots; tick_dt: control period (an interval that
  // lasts one tick is reported as [t, t + tick_dt)).
  ViolationMonitor(const SafetyProfile& profile, double robot_radius, double tick_dt, Sink sink);

  void Tick(const TickSnapshot& tick);
  // Closes every open interval at time t (end of the episode).
  void Finish(double t);

  // Intervals begun so far, by kind (open ones included).
  const std::array<int, kNumViolationKinds>& counts() const { return counts_; }
  // Positions of the violations active at the last tick, for the recorder's highlights.
  struct Active {
    ViolationKind kind;
    Eigen::Vector2d where;
  };
  const std::vector<Active>& active() const { return active_; }

 private:
  struct Open {
    ViolationEvent event;
    int64_t last_tick = 0;
  };
  void Report(ViolationKind kind, int robot, GeomOwner other, int other_index, Role role,
              double magnitude, const Eigen::Vector2d& where);
  void Emit(std::vector<ViolationEvent>& events);

  SafetyProfile profile_;
  double robot_radius_;
  double tick_dt_;
  Sink sink_;
  int64_t tick_ = 0;
  double time_ = 0.0;
  std::unordered_map<uint64_t, Open> open_;
  std::array<int, kNumViolationKinds> counts_{};
  std::vector<Active> active_;
};

}  // namespace sage
