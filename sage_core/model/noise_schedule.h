// The DDPM noise schedule beta_1..beta_K with alpha_k = 1 - beta_k and abar_k = prod alpha.
// Default: cosine (Nichol and Dhariwal 2021, s = 0.008) over K = 100 with betas clipped at 0.2,
// which gives abar_K = 2.6e-3 (small but not zero, so S_hat at k = K stays finite) and
// abar_10 = 0.972.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "sage_core/model/model_config.h"

namespace sage {

class NoiseSchedule {
 public:
  explicit NoiseSchedule(const DiffusionConfig& config);

  int steps() const { return steps_; }
  // Index k in 0..K; abar(0) = 1, beta(0) = 0.
  double beta(int k) const { return beta_.at(k); }
  double alpha_bar(int k) const { return alpha_bar_.at(k); }
  // abar_0..abar_K as a float tensor [K + 1].
  const torch::Tensor& alpha_bar_tensor() const { return alpha_bar_tensor_; }

 private:
  int steps_;
  std::vector<double> beta_, alpha_bar_;
  torch::Tensor alpha_bar_tensor_;
};

}  // namespace sage
