// Per-robot metrics of an executed episode (the embodied counterparts of SPEC section 7):
// progress, motion quality, kinematic and social violation rates, clearance and tracking error.
#pragma once

#include <array>
#include <vector>

#include "controllers/velocity_kinematics.h"
#include "harness/tick_snapshot.h"
#include "harness/violation_monitor.h"
#include "sage_core/plan.h"
#include "world/layout.h"
#include "world/safety_profile.h"

namespace sage {

// Hall's zones for the time shares (centre distance to the nearest entity).
inline constexpr double kIntimateZone = 0.45;
inline constexpr double kPersonalZone = 1.2;
inline constexpr double kSocialZone = 3.6;
// Below this speed a robot that has not reached its goal counts as stalled (m/s).
inline constexpr double kStallSpeed = 0.05;

struct RobotMetrics {
  // Progress.
  bool reached = false;
  double time_to_goal = -1.0;  // s; -1 when not reached
  double final_goal_distance = 0.0;
  double path_length = 0.0;    // m
  double shortest_path = 0.0;  // straight-line start-goal distance (m); walls ignored
  double spl = 0.0;            // success weighted by path length
  // Motion.
  double mean_speed = 0.0;
  double max_speed = 0.0;
  double mean_acceleration = 0.0;  // |dv/dt| of the world velocity
  double max_acceleration = 0.0;
  double rms_jerk = 0.0;
  double stalled_time = 0.0;  // s below kStallSpeed before reaching the goal
  // Executed kinematic violation rates (fraction of control ticks), SPEC section 3 limits.
  double speed_violation_rate = 0.0;
  double lateral_violation_rate = 0.0;
  double yaw_rate_violation_rate = 0.0;
  double max_lateral_slip = 0.0;
  double max_yaw_rate = 0.0;
  // Social and safety, measured on executed motion.
  double margin_breach_rate = 0.0;  // fraction of ticks with any margin breach
  double svr = 0.0;  // fraction of interaction pair-ticks inside the forward role ellipse
  double pir = 0.0;  // fraction of interaction pair-ticks within the personal radius
  long interaction_pair_ticks = 0;
  std::array<double, 3> zone_share{};  // time shares: intimate, personal, social band
  double min_entity_distance = 1e9;    // centre distance (m)
  double min_entity_clearance = 1e9;   // centre distance minus both circumscribed radii
  double min_robot_distance = 1e9;
  double min_wall_clearance = 1e9;  // to the robot's circumscribed circle
  // Contacts (violation intervals) by kind; robot-entity split by the entity's role.
  int contacts_entity = 0;
  std::array<int, 3> contacts_entity_by_role{};
  int contacts_robot = 0;
  int contacts_wall = 0;
  // Plans: tracking of executed versus planned positions at the plan's step times, and the
  // planned velocity sequences' own kinematic violations (SPEC section 3) as planned.
  double mean_tracking_error = 0.0;
  double max_tracking_error = 0.0;
  long tracking_samples = 0;
  long planned_steps = 0;
  double plan_speed_violation_rate = 0.0;
  double plan_lateral_violation_rate = 0.0;
  double plan_yaw_rate_violation_rate = 0.0;
  bool success() const { return reached && contacts_entity + contacts_robot + contacts_wall == 0; }
};

class EpisodeMetrics {
 public:
  EpisodeMetrics(const SafetyProfile& profile, const Layout& layout, double robot_radius,
                 double tick_dt, const std::vector<Eigen::Vector2d>& starts,
                 const std::vector<Eigen::Vector2d>& goals);

  void Tick(const TickSnapshot& tick);
  void Event(const ViolationEvent& event);
  // A plan chosen for robot j at time t from pose (p0, theta0).
  void PlanIssued(int robot, double t, const Eigen::Vector2d& p0, double theta0,
                  const VelocitySequence& velocities);
  // The executed position of robot j at time t, compared with the plan active at t.
  void Track(int robot, double t, const Eigen::Vector2d& position);

  std::vector<RobotMetrics> Finish(double duration) const;

 private:
  struct Accumulator {
    RobotMetrics m;
    double speed_sum = 0.0, accel_sum = 0.0, jerk_sq_sum = 0.0;
    long ticks = 0, accel_ticks = 0, jerk_ticks = 0;
    long speed_viol = 0, lateral_viol = 0, yaw_viol = 0, breach_ticks = 0;
    long svr_ticks = 0, pir_ticks = 0;
    std::array<long, 3> zone_ticks{};
    Eigen::Vector2d last_position, last_velocity = Eigen::Vector2d::Zero();
    Eigen::Vector2d last_accel = Eigen::Vector2d::Zero();
    bool has_last = false, has_accel = false;
    double tracking_sum = 0.0;
    long plan_speed = 0, plan_lateral = 0, plan_yaw = 0;
    // The active plan: planned positions p^1..p^T and their times.
    double plan_t0 = 0.0;
    std::array<Eigen::Vector2d, kPredSteps> plan_positions;
    int next_step = kPredSteps;  // first step whose time has not been checked
  };
  SafetyProfile profile_;
  Layout layout_;
  double robot_radius_;
  double tick_dt_;
  std::vector<Accumulator> robots_;
};

}  // namespace sage
