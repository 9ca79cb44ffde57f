// The robot-only guided correction of one reverse diffusion step (SPEC section 6):
// g = Clip_grad(M_R grad J(S_hat)), S~ = Pi_vel(S_hat - Clip_step(lambda g)).
#pragma once

#include <torch/torch.h>

#include "sage_core/guidance/energy.h"

namespace sage {

struct GuidanceConfig {
  bool enabled = true;
  double lambda = 0.05;
  double grad_clip = 1.0;          // trajectory-wise L2 norm bound on g
  double step_clip = 0.05;         // trajectory-wise L2 norm bound on lambda g
  double speed_cap_factor = 1.25;  // Pi_vel caps robot speeds at this times v_max
  EnergyWeights weights;
  // The gradient through LibTorch's autograd instead of the hand-written one
  // (energy_gradient.h), which equals it within rounding at a fraction of the cost; tensors off
  // the CPU always take autograd.
  bool autograd = false;
};

struct GuidanceResult {
  torch::Tensor corrected;  // S~, same shape as S_hat; entity rows bit-identical to S_hat
  torch::Tensor energy;     // [N] J(S_hat) before the correction
};

// s_hat: [N, A, T, 2] clean estimate in normalised units (velocity / velocity_scale) with the
// robots in agents [0, R) and entities in [R, R + E) as laid out by `context`. The gradient is
// taken with respect to s_hat (normalised units), by hand or through autograd
// (GuidanceConfig::autograd); the speed cap is applied in m/s. Does not modify s_hat.
// Details: the gradient is of sum_rows J on a detached copy, under a local AutoGradMode(true), so
// callers may (and the sampler does) hold a NoGradGuard; do not call under c10::InferenceMode.
// Clip_grad and Clip_step scale each robot's [T, 2] block to the bound (norms in s_hat units);
// Pi_vel scales each robot step whose speed exceeds speed_cap_factor * profile.v_max.
// Entity agents and padding robots (robot_mask false) are copied into the result, bit for bit.
// enabled == false returns s_hat itself and J(S_hat) evaluated without gradient.
GuidanceResult GuidedCorrection(const torch::Tensor& s_hat, double velocity_scale,
                                const EnergyContext& context, const GuidanceConfig& config);

}  // namespace sage
