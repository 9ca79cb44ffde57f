// The differentiable safety-social energy J of SPEC section 6 (collision,
// social, kinematic, goal) on integrated positions, batched over scenes and
// samples, every term switchable.
#pragma once

#include <torch/torch.h>

#include "world/heading.h"
#include "world/safety_profile.h"

namespace sage {

struct EnergyWeights {
  double w_col = 2.0;
  double w_soc = 1.0;
  double w_kin = 0.1;
  double w_goal = 0.3;
  double sigma_col = 0.8;
  double w_r2r = 1.5;  // the profile's value is used by the planners; tests set
                       // it directly
  bool use_col = true;
  bool use_soc = true;
  bool use_kin = true;
  bool use_goal = true;
  bool use_r2r = true;  // the robot-robot part of J_col
};

// Static context of the energy for a batch of N independent rows (scene x
// sample), in world units (metres, m/s). Padding rows/agents carry mask = false
// and contribute nothing.
struct EnergyContext {
  torch::Tensor robot_p0;       // [N, R, 2]
  torch::Tensor robot_theta0;   // [N, R]     heading before the first step
  torch::Tensor robot_goal;     // [N, R, 2]
  torch::Tensor robot_radius;   // [N, R]     circumscribed radius
  torch::Tensor robot_mask;     // [N, R]     bool
  torch::Tensor entity_p0;      // [N, E, 2]
  torch::Tensor entity_radius;  // [N, E]
  torch::Tensor entity_sigma;   // [N, E, 2] (sigma_lon, sigma_lat) of its role
  torch::Tensor entity_mask;    // [N, E]     bool
  // Optional [N, E, T] bool: false drops every pair term of that entity at that
  // step (recorded futures with gaps, as the metrics use them). Undefined =
  // every step of a real entity counts.
  torch::Tensor entity_step_mask;
  SafetyProfile profile;  // d_safe, v_max, v_lat_max, omega_max
  double dt = 0.4;
};

// kHeadingEpsilon, the epsilon of theta = atan2(v_y, v_x + eps) (SPEC section 3), comes from
// world/heading.h, so that J_soc, the metrics' SVR and the harness's kinematics agree on the
// heading.

// Squared-distance floor under every square root (distances, speeds): sqrt(d^2
// + floor) has a finite (zero) derivative at d = 0 where |d| has none, and
// differs from |d| by at most 3.2e-5.
inline constexpr double kNormFloorSquared = 1e-9;

struct EnergyTerms {
  torch::Tensor col;    // [N] J_col (robot-entity plus w_R2R times robot-robot)
  torch::Tensor soc;    // [N]
  torch::Tensor kin;    // [N]
  torch::Tensor goal;   // [N]
  torch::Tensor total;  // [N] weighted sum of the enabled terms
};

// robot_vel [N, R, T, 2] and entity_vel [N, E, T, 2] in m/s (T >= 1).
// Differentiable in both; computed in robot_vel's dtype and device (the context
// is converted). Padding agents may hold any value, even NaN: they contribute
// exactly 0 and receive exactly zero gradient. A disabled term (use_* = false)
// is not computed and reads 0 in EnergyTerms. Throws std::invalid_argument on
// inconsistent shapes.
EnergyTerms ComputeEnergy(const EnergyContext& context, const torch::Tensor& robot_vel,
                          const torch::Tensor& entity_vel, const EnergyWeights& weights);

}  // namespace sage
