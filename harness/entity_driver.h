// Moves the scenario's entities: replays recorded trajectories (interpolated, heading from motion)
// or simulates the role-aware social force reacting to robots, other entities and walls.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

#include "controllers/pose2.h"
#include "sage_core/sim/social_force.h"
#include "world/layout.h"
#include "world/route.h"
#include "world/scenario.h"

namespace sage {

struct EntityState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double heading = 0.0;
  Role role = Role::kPha;
  Eigen::Vector2d geometry = Eigen::Vector2d::Zero();  // (length, width)
  double radius = 0.0;                                 // circumscribed
};

// kScenario: simulate entities that have a behaviour, replay the others. kReplay: replay every
// entity (a recorded trajectory is required). kSocialForce: simulate every entity, deriving a
// behaviour from the recorded trajectory where the scenario has none.
enum class EntityMotionMode { kScenario, kReplay, kSocialForce };
std::string_view EntityMotionModeName(EntityMotionMode mode);

class EntityDriver {
 public:
  // Throws HarnessError naming the entity when the mode needs data the scenario lacks. The
  // default forces are the model's with the contact forces of Helbing, Farkas and Vicsek, the
  // robots' oriented footprints and 5 ms sub-steps (SocialForceParams::WithBodies).
  EntityDriver(const Scenario& scenario, const Layout& layout, EntityMotionMode mode,
               const SocialForceParams& params = SocialForceParams::WithBodies());

  // Advances every entity from the previous update to time t. Robots (poses, velocities; their
  // 0.6 x 0.5 m footprints oriented by the yaw) repel simulated entities that see them, socially
  // and on contact, but are not moved by them.
  void Update(double t, const std::vector<Pose2>& robot_poses,
              const std::vector<Eigen::Vector2d>& robot_velocities);

  const std::vector<EntityState>& states() const { return states_; }
  // Position at time t >= the last update time: exact for replays, constant-velocity
  // extrapolation for simulated entities (used to move mocap bodies between control ticks).
  Eigen::Vector2d PositionAt(int entity, double t) const;

 private:
  struct Simulated {
    int entity;  // index into the scenario's entities
    std::vector<Eigen::Vector2d> waypoints;
    size_t next_waypoint = 0;
    // The first corner of a route around the walls to the next waypoint while that waypoint is
    // out of sight (an entity pushed back through a door by the crowd walks round the wall
    // instead of pressing into it), re-checked every kDetourCheckPeriod.
    std::optional<Eigen::Vector2d> detour;
    double next_detour_check = 0.0;
    double start_time = 0.0;
    double desired_speed = 0.0;
    bool loop = false;
    RobotAwareness robot_awareness = RobotAwareness::kAware;
    Attention attention = Attention::kAttentive;
  };

  void UpdateReplay(int entity, double t);
  void UpdateHeading(EntityState& state);
  // Heading of a simulated entity after a step of dt: towards its velocity, riders and vehicles
  // within their turning radius.
  void UpdateSimulatedHeading(EntityState& state, double dt);

  std::vector<EntitySpec> specs_;
  std::vector<bool> simulated_flag_;
  std::vector<Simulated> simulated_;
  Layout layout_;                         // the static map the detours are planned on
  std::optional<RouteGrid> detour_grid_;  // its clearance grid, built at the first detour
  std::vector<Obstacle> obstacles_;
  SocialForceModel model_;
  std::vector<EntityState> states_;
  std::vector<SocialForceAgent> agents_;  // scratch: simulated entities, then robots
  double time_ = 0.0;
};

}  // namespace sage
