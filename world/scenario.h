// A scenario: the layout, robots (start pose, goal), entities (role, geometry, a recorded
// trajectory and/or a behaviour) and thresholds of one episode; read from and written to JSON.
// The schema is documented in world/SCENARIO.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "world/layout.h"
#include "world/roles.h"
#include "world/safety_profile.h"

namespace sage {

// Positions sampled every dt seconds from t0 (seconds of scenario time).
struct TimedTrajectory {
  double t0 = 0.0;
  double dt = 0.4;
  std::vector<Eigen::Vector2d> points;

  double EndTime() const { return t0 + dt * (points.empty() ? 0 : points.size() - 1); }
  // Linear interpolation; holds the first/last point outside [t0, EndTime()].
  Eigen::Vector2d PositionAt(double t) const;
  // Finite-difference velocity of the segment containing t; zero outside the trajectory.
  Eigen::Vector2d VelocityAt(double t) const;
};

// How a simulated entity perceives the robots: aware keeps clear of their footprints as of any
// body (social and contact forces); invisible ignores them and walks through them, as CrowdNav's
// invisible-robot test setting does.
enum class RobotAwareness { kAware, kInvisible };
// HuNavSim-style attention: attentive is the calibrated model; distracted reacts late and weakly
// to the others (no anticipation of their motion, half the social repulsion); hurried walks 30 %
// faster and keeps less berth (0.6 times the repulsion range). Numbers: harness/entity_driver.cc.
enum class Attention { kAttentive, kDistracted, kHurried };

// Role-aware social-force behaviour (Helbing and Molnar 1995): walk from start through the
// waypoints, reacting to robots, other entities and walls.
struct SocialForceBehaviour {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> waypoints;
  double desired_speed = 0.0;  // 0: the role's nominal speed
  double start_time = 0.0;     // stands still at start before this time
  bool loop = false;           // cycle through the waypoints forever
  RobotAwareness robot_awareness = RobotAwareness::kAware;
  Attention attention = Attention::kAttentive;
};

struct EntitySpec {
  std::string name;
  Role role = Role::kPha;
  Eigen::Vector2d geometry = Eigen::Vector2d::Zero();  // (length, width); role default if unset
  std::optional<TimedTrajectory> trajectory;           // replayed when present
  std::optional<SocialForceBehaviour> behaviour;       // simulated when present
};

struct RobotSpec {
  std::string name;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  // The route's intermediate points, start and goal excluded; empty: the harness plans the
  // route over the layout (world/route.h).
  std::vector<Eigen::Vector2d> waypoints;
  std::optional<TimedTrajectory> expert;  // ground-truth future of generated episodes
};

// Physical parameters of the differential-drive robot model built by mjcf/scene_builder.h (the
// committed mjcf/robot.xml is this model with the defaults). The footprint is the robot role's
// 0.6 x 0.5 m (SPEC section 2): the chassis is 0.6 m long and the wheels' outer faces are
// track_width + wheel_width apart, which must not exceed 0.5 m.
struct RobotModelSpec {
  double wheel_radius = 0.10;      // m
  double track_width = 0.44;       // distance between the wheel contact points (m)
  double chassis_mass = 18.0;      // kg; wheels and casters add about 2 kg
  double wheel_max_speed = 32.0;   // rad/s at the actuator (v = 3.2 m/s)
  double wheel_max_torque = 12.0;  // N m, the actuator force limit
  double wheel_width = 0.06;       // tyre width (m)
  double wheel_mass = 0.8;         // kg each
  double wheel_friction = 1.0;     // sliding friction coefficient of the tyres (rubber on floor)
  double wheel_kv = 20.0;          // velocity-servo gain of the wheel motors (N m s / rad)
  double wheel_armature = 0.03;    // reflected rotor inertia of the geared motors (kg m^2)
  double chassis_height = 0.20;    // m
  double ground_clearance = 0.05;  // floor to the chassis underside (m)
  double caster_radius = 0.05;     // passive ball casters, front and back (m)
  double caster_mass = 0.2;        // kg each
  // The base's acceleration limits, enforced by the tracker (its speed limits are the profile's
  // v_max and omega_max). A 20 kg indoor base of this size accelerates at 1-2.5 m/s^2 (ROS
  // base_local_planner's defaults: 2.5 m/s^2 and 3.2 rad/s^2; TurtleBot- and Jackal-class
  // configurations ship 1-2 m/s^2); 1.5 m/s^2 and 3 rad/s^2 reach 1.2 m/s in 0.8 s and brake
  // from it within 0.5 m.
  double linear_acceleration_max = 1.5;   // m/s^2
  double angular_acceleration_max = 3.0;  // rad/s^2
};

// The field's episode protocol (CrowdNav, SocNavBench; ../BENCHMARKS.md): each robot has its own
// time limit max(min_seconds, factor x route length / cruise speed), capped by the scenario's
// duration, and is done at its goal or at its limit.
struct TimeLimitSpec {
  double factor = 3.0;        // k: multiples of the ideal time along the route
  double min_seconds = 10.0;  // T_min (s)
};

// Limits of the schema, enforced by the reader with a one-line error before any work starts:
// far above the paper's largest scenes (20 robots, SDD crowds of a few hundred) and its 120 s
// episodes, low enough that a typo cannot ask for hours of physics or gigabytes of model.
inline constexpr int kMaxScenarioRobots = 100;
inline constexpr int kMaxScenarioEntities = 2000;
inline constexpr double kMaxScenarioDuration = 3600.0;  // s

struct Scenario {
  std::string name;
  uint64_t seed = 0;
  double duration = 30.0;  // seconds: the longest the episode may run
  TimeLimitSpec time_limit;
  SafetyProfile profile;
  LayoutSpec layout;
  RobotModelSpec robot_model;
  std::vector<RobotSpec> robots;
  std::vector<EntitySpec> entities;
};

// Every problem with a scenario file is reported as one line: "<file>: <field>: <what>".
class ScenarioError : public InputError {
 public:
  using InputError::InputError;
};

// Parses and validates (types, finiteness, known role and layout, robots and goals clear of
// walls). `source` names the file in error messages.
Scenario ParseScenario(const std::string& json_text, const std::string& source);
Scenario LoadScenario(const std::string& path);
std::string ScenarioToJson(const Scenario& scenario);  // round-trips through ParseScenario
void SaveScenario(const Scenario& scenario, const std::string& path);  // atomic

// Role-default geometry when an entity leaves it unset.
Eigen::Vector2d EntityGeometry(const EntitySpec& entity);

}  // namespace sage
