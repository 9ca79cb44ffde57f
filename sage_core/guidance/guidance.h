// The robot-only guided correction of one reverse diffusion step (SPEC section 6):
// g = Clip_grad(M_R grad J(S_hat)), S~ = Pi_vel(S_hat - Clip_step(lambda g)).
#pragma once

#include <torch/torch.h>

#include "sage_core/guidance/energy.h"

namespace sage {

struct GuidanceConfig {
  bool enabled = true;
  double lambda = 0.05;
  double grad_clip = 1.0;        // trajectory-wise L2 norm bound on g
  double step_clip = 0.05;       // trajectory-wise L2 norm bound on lambda g
  double speed_cap_factor = 1.25;  // Pi_vel caps robot speeds at this times v_max
  EnergyWeights weights;
};

struct GuidanceResult {
  torch::Tensor corrected;  // S~, same shape as S_hat; entity rows bit-identical to S_hat
  torch::Tensor energy;     // [N] J(S_hat) before the correction
};

// s_hat: [N, A, T, 2] clean estimate in normalised units (velocity / velocity_scale) with the
// robots in agents [0, R) and entities in [R, R + E) as laid out by `context`. The gradient is
// taken with respect to s_hat (normalised units) through autograd; the speed cap is applied in
// m/s. Does not modify s_hat.
GuidanceResult GuidedCorrection(const torch::Tensor& s_hat, double velocity_scale,
                                const EnergyContext& context, const GuidanceConfig& config);

}  // namespace sage
