// Role-aware social-force model (Helbing and Molnar 1995): the behaviour of simulated entities in
// the harness and the data generator, and the core of the Social Force planner.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "world/layout.h"
#include "world/roles.h"

namespace sage {

// Parameters of the forces an agent of one role exerts and feels: tau, max_speed_factor,
// max_speed and max_interaction are felt (they shape the agent's own motion); agent_strength and
// agent_range are exerted (they set how strongly others are pushed away from an agent of this
// role).
struct SocialForceRoleParams {
  double relaxation_time = 0.5;   // tau: how fast the desired velocity is approached (s)
  double agent_strength = 2.1;    // A of the agent-agent repulsion (m/s^2)
  double agent_range = 0.3;       // B of the agent-agent repulsion (m)
  double max_speed_factor = 1.3;  // speeds are capped at this times the desired speed
  double max_speed = 1e9;         // absolute speed cap of the role (m/s)
  double max_interaction = 1e9;   // bound on the summed agent-agent acceleration felt (m/s^2)
};

struct SocialForceParams {
  std::array<SocialForceRoleParams, kNumRoles> role;  // indexed by RoleId; defaults per role
  double anisotropy = 0.35;                           // lambda: weight of forces from behind
  double wall_strength = 10.0;                        // A of the wall repulsion (m/s^2)
  double wall_range = 0.2;                            // B of the wall repulsion (m)
  double interaction_cutoff = 8.0;  // agents farther apart than this do not interact (m)
  double wall_cutoff = 2.0;  // walls farther than this (beyond the agent's radius) are ignored
  // Delta t of Helbing and Molnar's elliptical specification (2 s in their paper): a moving
  // agent b repels a with A exp((r_ab - b_ab) / B) along the normal of the ellipse through a with
  // foci p_b and p_b + v_b Delta t, 2 b_ab = sqrt((|r| + |r - v_b Delta t|)^2 - |v_b Delta t|^2),
  // so that agents step out of the way of where others are going. For a standing b, and for
  // anticipation 0, this is the circular A exp((r_ab - d_ab) / B) n_ab. The circular form stalls
  // mixed crowds (in the open layout 36 % of pedestrian steps crawl below 0.2 m/s, 2 % with 2 s;
  // see sage_core/sim/README.md), hence the default.
  double anticipation_time = 2.0;
  // Every pair force is capped at this times the exerting role's A (the elliptical force grows
  // without bound on the path of a fast agent; also bounds the push apart of overlapping bodies).
  double interaction_cap = 5.0;
  SocialForceParams();
};

struct SocialForceAgent {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double radius = 0.25;        // circumscribed radius (m)
  double desired_speed = 1.3;  // m/s; 0 stands still
  Role role = Role::kPha;
  bool reactive = true;  // false: moved from outside (robots), exerts forces only
  // True for a final goal: the desired speed falls to |goal - p| / (4 tau) near it, which makes
  // the approach critically damped (d'' + d'/tau + d/(4 tau^2) = 0), so the agent comes to rest
  // on the goal without overshoot. False for waypoints passed at speed.
  bool stop_at_goal = false;
};

class SocialForceModel {
 public:
  explicit SocialForceModel(SocialForceParams params = {});

  // Acceleration of every agent (zero for non-reactive agents).
  std::vector<Eigen::Vector2d> Accelerations(const std::vector<SocialForceAgent>& agents,
                                             const std::vector<Obstacle>& obstacles) const;
  // The same into a caller-owned buffer (resized to agents.size()); no allocation once it fits.
  void Accelerations(const std::vector<SocialForceAgent>& agents,
                     const std::vector<Obstacle>& obstacles,
                     std::vector<Eigen::Vector2d>& out) const;

  // Semi-implicit Euler step of the reactive agents, speeds capped per role.
  void Step(std::vector<SocialForceAgent>& agents, const std::vector<Obstacle>& obstacles,
            double dt) const;
  // The same with a caller-owned scratch buffer for the accelerations.
  void Step(std::vector<SocialForceAgent>& agents, const std::vector<Obstacle>& obstacles,
            double dt, std::vector<Eigen::Vector2d>& scratch) const;

  // Speed cap of an agent: min(max_speed_factor * desired_speed, max_speed) of its role.
  double SpeedCap(const SocialForceAgent& agent) const;

  const SocialForceParams& params() const { return params_; }

 private:
  SocialForceParams params_;
};

// The velocity the driving term relaxes to: desired speed towards the goal (slowed near a
// final goal), zero on the goal.
Eigen::Vector2d DesiredVelocity(const SocialForceAgent& agent, const SocialForceParams& params);

// Outward unit normal of an obstacle at p: the direction of steepest increase of
// SignedDistance(obstacle, p) (analytic for boxes and cylinders; inside a box, the nearest face).
Eigen::Vector2d ObstacleNormal(const Obstacle& obstacle, const Eigen::Vector2d& p);

}  // namespace sage
