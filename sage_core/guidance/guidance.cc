#include "sage_core/guidance/guidance.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include "sage_core/guidance/energy_gradient.h"

namespace sage {
namespace {

using torch::indexing::Slice;

// Scales each [T, 2] block of `x` ([N, R, T, 2]) so that its L2 norm is at most
// `bound`.
torch::Tensor ClipBlockNorm(const torch::Tensor& x, double bound) {
  const torch::Tensor norm = x.pow(2).sum({2, 3}, /*keepdim=*/true).sqrt();
  const torch::Tensor scale = (bound / norm.clamp_min(1e-30)).clamp_max(1.0);
  return x * scale;
}

}  // namespace

GuidanceResult GuidedCorrection(const torch::Tensor& s_hat, double velocity_scale,
                                const EnergyContext& context, const GuidanceConfig& config) {
  if (!s_hat.defined() || s_hat.dim() != 4 || s_hat.size(3) != 2) {
    throw std::invalid_argument("GuidedCorrection: s_hat must be [N, A, T, 2]");
  }
  if (!(velocity_scale > 0.0)) {
    throw std::invalid_argument("GuidedCorrection: velocity_scale must be > 0");
  }
  if (!context.robot_mask.defined() || !context.entity_mask.defined() ||
      context.robot_mask.dim() != 2 || context.entity_mask.dim() != 2) {
    throw std::invalid_argument(
        "GuidedCorrection: context.robot_mask [N, R] and context.entity_mask "
        "[N, E] are required");
  }
  const int64_t r = context.robot_mask.size(1);
  const int64_t e = context.entity_mask.size(1);
  if (s_hat.size(1) != r + e) {
    std::ostringstream msg;
    msg << "GuidedCorrection: s_hat has " << s_hat.size(1) << " agents, the context lays out " << r
        << " robots + " << e << " entities";
    throw std::invalid_argument(msg.str());
  }

  GuidanceResult result;
  if (!config.enabled) {
    torch::NoGradGuard no_grad;
    result.corrected = s_hat;
    result.energy = ComputeEnergy(context, s_hat.slice(1, 0, r) * velocity_scale,
                                  s_hat.slice(1, r, r + e) * velocity_scale, config.weights)
                        .total.detach();
    return result;
  }

  torch::Tensor grad_robot;
  if (!config.autograd && s_hat.device().is_cpu()) {
    torch::NoGradGuard no_grad;
    const EnergyGradient hand =
        ComputeEnergyGradient(context, s_hat.slice(1, 0, r) * velocity_scale,
                              s_hat.slice(1, r, r + e) * velocity_scale, config.weights);
    result.energy = hand.total;
    grad_robot = hand.robot_grad * velocity_scale;  // d/d s_hat = d/d v * dv/d s_hat
  } else {
    // The gradient is taken on a detached leaf, so the caller's graph (if any) is
    // untouched and the sampler may run under NoGradGuard.
    torch::AutoGradMode enable_grad(true);
    const torch::Tensor leaf = s_hat.detach().clone().requires_grad_(true);
    const EnergyTerms terms =
        ComputeEnergy(context, leaf.slice(1, 0, r) * velocity_scale,
                      leaf.slice(1, r, r + e) * velocity_scale, config.weights);
    result.energy = terms.total.detach();
    if (terms.total.requires_grad()) {
      const torch::Tensor grad =
          torch::autograd::grad({terms.total.sum()}, {leaf}, /*grad_outputs=*/{},
                                /*retain_graph=*/false, /*create_graph=*/false,
                                /*allow_unused=*/true)[0];
      grad_robot = grad.defined() ? grad.slice(1, 0, r) : torch::zeros_like(leaf.slice(1, 0, r));
    } else {
      grad_robot = torch::zeros_like(s_hat.slice(1, 0, r));
    }
  }

  torch::NoGradGuard no_grad;
  const auto bool_opts = torch::TensorOptions().dtype(torch::kBool).device(s_hat.device());
  const torch::Tensor robot_mask = context.robot_mask.to(bool_opts).unsqueeze(-1).unsqueeze(-1);
  // M_R: only real robots are corrected; entity gradients are dropped with the
  // slice above.
  const torch::Tensor g = ClipBlockNorm(torch::where(robot_mask, grad_robot, 0.0),
                                        config.grad_clip);                        // Clip_grad
  const torch::Tensor step = ClipBlockNorm(config.lambda * g, config.step_clip);  // Clip_step
  const torch::Tensor robot_hat = s_hat.slice(1, 0, r);
  torch::Tensor robot_new = robot_hat - step;
  // Pi_vel: cap each step's speed at speed_cap_factor * v_max (m/s), i.e. in
  // s_hat units / scale.
  const double cap = config.speed_cap_factor * context.profile.v_max / velocity_scale;
  const torch::Tensor speed = robot_new.pow(2).sum(-1, /*keepdim=*/true).sqrt();
  robot_new = robot_new * (cap / speed.clamp_min(1e-30)).clamp_max(1.0);
  robot_new = torch::where(robot_mask, robot_new, robot_hat);

  // Entity components are copied, never recomputed, so they stay bit-for-bit
  // identical.
  result.corrected = s_hat.detach().clone();
  result.corrected.slice(1, 0, r).copy_(robot_new);
  return result;
}

}  // namespace sage
