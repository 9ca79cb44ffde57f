// Per-robot metrics of an executed episode (the embodied counterparts of SPEC section 7):
// progress, motion quality, kinematic and social violation rates, clearance and tracking error.
#pragma once

#include <array>
#include <string_view>
#include <utility>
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
// A robot that timed out is stuck when it moved less than kStuckDistance over the last
// min(kStuckWindow, a third of its time limit) before its limit.
inline constexpr double kStuckDistance = 0.5;  // m
inline constexpr double kStuckWindow = 10.0;   // s

// The standard triple of the field (CrowdNav, SocNavBench, Arena-Rosnav): a robot succeeds when
// it reaches its goal within its time limit with no at-fault contact, collides when it had an
// at-fault contact before it was done, and times out otherwise.
enum class EpisodeOutcome { kSuccess, kCollision, kTimeout };
std::string_view EpisodeOutcomeName(EpisodeOutcome outcome);

// Why a robot's episode ended (it stops and stays where it is).
enum class DoneReason { kNotDone, kGoal, kTimeLimit, kCollision };

struct RobotMetrics {
  // The protocol.
  EpisodeOutcome outcome = EpisodeOutcome::kTimeout;
  bool stuck = false;       // timed out without moving (kStuckDistance)
  double time_limit = 0.0;  // s (world/time_limit.h)
  double done_time = -1.0;  // s; -1 when the episode ended first
  DoneReason done_reason = DoneReason::kNotDone;
  double first_at_fault_time = -1.0;  // onset of its first at-fault contact; -1 for none
  // Contacts the robot moved into before it was done, by kind, and contacts others moved into
  // it (any time); the counts under "contacts" below are every contact, attributed or not.
  int at_fault_entity = 0;
  int at_fault_robot = 0;
  int at_fault_wall = 0;
  int hit_by = 0;
  int at_fault() const { return at_fault_entity + at_fault_robot + at_fault_wall; }
  // Progress.
  bool reached = false;
  double time_to_goal = -1.0;  // s; -1 when not reached
  double final_goal_distance = 0.0;
  double path_length = 0.0;    // m
  double shortest_path = 0.0;  // the route's length (m): around the walls, with clearance
  double spl = 0.0;            // success weighted by path length
  // Motion.
  double mean_speed = 0.0;
  double max_speed = 0.0;
  double mean_acceleration = 0.0;  // |dv/dt| of the world velocity
  double max_acceleration = 0.0;
  double rms_jerk = 0.0;
  double stalled_time = 0.0;         // s below kStallSpeed before reaching the goal
  double monitor_slowed_time = 0.0;  // s the collision monitor slowed it (before it was done)
  double monitor_wall_time = 0.0;    // of which for a wall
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
  bool success() const { return outcome == EpisodeOutcome::kSuccess; }
};

class EpisodeMetrics {
 public:
  // route_lengths and time_limits per robot.
  EpisodeMetrics(const SafetyProfile& profile, const Layout& layout, double robot_radius,
                 double tick_dt, const std::vector<double>& route_lengths,
                 const std::vector<double>& time_limits);

  void Tick(const TickSnapshot& tick);
  void Event(const ViolationEvent& event);
  // A plan chosen for robot j at time t from pose (p0, theta0).
  void PlanIssued(int robot, double t, const Eigen::Vector2d& p0, double theta0,
                  const VelocitySequence& velocities);
  // The executed position of robot j at time t, compared with the plan active at t.
  void Track(int robot, double t, const Eigen::Vector2d& position);
  // Robot j's episode ended at time t; its motion and social metrics stop there.
  void Done(int robot, double t, DoneReason reason);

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
    struct Contact {
      ViolationKind kind;
      double start;
      bool at_fault;
    };
    std::vector<Contact> contacts;
    std::vector<std::pair<double, Eigen::Vector2d>> trail;  // (t, position) of every tick
  };
  SafetyProfile profile_;
  Layout layout_;
  double robot_radius_;
  double tick_dt_;
  std::vector<Accumulator> robots_;
};

}  // namespace sage
