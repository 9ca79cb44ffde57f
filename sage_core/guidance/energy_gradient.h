// The energy J of energy.h and its gradient with respect to the robots' planned velocities,
// written out by hand: one pass over plain arrays per reverse step instead of LibTorch's ~150
// small autograd operations, equal to ComputeEnergy and its autograd gradient within rounding.
#pragma once

#include <torch/torch.h>

#include "sage_core/guidance/energy.h"

namespace sage {

struct EnergyGradient {
  torch::Tensor total;       // [N] J, as ComputeEnergy(...).total
  torch::Tensor robot_grad;  // [N, R, T, 2] dJ / d robot_vel; zero for padding robots
};

// Same arguments, masks and conventions as ComputeEnergy (every term switchable; padding agents
// and obstacles contribute nothing, whatever they hold). The entities' velocities enter as
// constants: guidance corrects the robots only. Computed in double on the CPU, returned in
// robot_vel's dtype. Where autograd's derivative is a convention (|x| or relu at 0, a tie of
// max) this takes the same one. Throws std::invalid_argument on a tensor that is not on the
// CPU or has the wrong shape.
EnergyGradient ComputeEnergyGradient(const EnergyContext& context, const torch::Tensor& robot_vel,
                                     const torch::Tensor& entity_vel, const EnergyWeights& weights);

}  // namespace sage
