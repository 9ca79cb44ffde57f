#include "sage_core/model/noise_schedule.h"

#include <algorithm>
#include <cmath>

namespace sage {

NoiseSchedule::NoiseSchedule(const DiffusionConfig& config) : steps_(config.steps) {
  const int K = config.steps;
  beta_.assign(K + 1, 0.0);
  alpha_bar_.assign(K + 1, 1.0);
  const double pi = std::acos(-1.0);
  auto f = [&](int k) {
    const double s = config.cosine_offset;
    const double c = std::cos((static_cast<double>(k) / K + s) / (1.0 + s) * pi / 2.0);
    return c * c;
  };
  for (int k = 1; k <= K; ++k) {
    double beta;
    if (config.schedule == "linear") {
      beta = K == 1 ? config.beta_min
                    : config.beta_min + (config.beta_max - config.beta_min) * (k - 1) / (K - 1);
    } else {
      beta = std::min(1.0 - f(k) / f(k - 1), config.beta_max);
    }
    beta_[k] = beta;
    alpha_bar_[k] = alpha_bar_[k - 1] * (1.0 - beta);
  }
  std::vector<float> ab(alpha_bar_.begin(), alpha_bar_.end());
  alpha_bar_tensor_ = torch::from_blob(ab.data(), {K + 1}, torch::kFloat32).clone();
}

}  // namespace sage
