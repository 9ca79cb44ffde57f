// Role-aware social-force model (Helbing and Molnar 1995): the behaviour of simulated entities in
// the harness and the data generator, and the core of the Social Force planner.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mjcf/layout.h"
#include "mjcf/roles.h"

namespace sage {

// Parameters of the forces an agent of one role exerts and feels.
struct SocialForceRoleParams {
  double relaxation_time = 0.5;  // tau: how fast the desired velocity is approached (s)
  double agent_strength = 2.1;   // A of the agent-agent repulsion (m/s^2)
  double agent_range = 0.3;      // B of the agent-agent repulsion (m)
  double max_speed_factor = 1.3; // speeds are capped at this times the desired speed
};

struct SocialForceParams {
  std::array<SocialForceRoleParams, kNumRoles> role;  // indexed by RoleId; defaults per role
  double anisotropy = 0.35;      // lambda: weight of forces from behind
  double wall_strength = 10.0;   // A of the wall repulsion (m/s^2)
  double wall_range = 0.2;       // B of the wall repulsion (m)
  double interaction_cutoff = 8.0;  // agents farther apart than this do not interact (m)
  SocialForceParams();
};

struct SocialForceAgent {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double radius = 0.25;         // circumscribed radius (m)
  double desired_speed = 1.3;   // m/s; 0 stands still
  Role role = Role::kPha;
  bool reactive = true;         // false: moved from outside (robots), exerts forces only
};

class SocialForceModel {
 public:
  explicit SocialForceModel(SocialForceParams params = {});

  // Acceleration of every agent (zero for non-reactive agents).
  std::vector<Eigen::Vector2d> Accelerations(const std::vector<SocialForceAgent>& agents,
                                             const std::vector<Obstacle>& obstacles) const;

  // Semi-implicit Euler step of the reactive agents, speeds capped per role.
  void Step(std::vector<SocialForceAgent>& agents, const std::vector<Obstacle>& obstacles,
            double dt) const;

  const SocialForceParams& params() const { return params_; }

 private:
  SocialForceParams params_;
};

}  // namespace sage
