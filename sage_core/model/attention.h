// Hand-written masked attention pieces (LibTorch 1.13 has no fused attention): finite large
// negative logits for masked keys, so that a row without any allowed key never yields NaN.
#pragma once

#include <torch/torch.h>

namespace sage {

inline constexpr float kMaskedLogit = -1e9f;

// 0 where `mask` is true, kMaskedLogit where false (float, same shape as mask).
torch::Tensor MaskBias(const torch::Tensor& mask);

// softmax over the last dimension of logits with masked keys excluded; rows without any
// allowed key are all zero. `mask` (bool) broadcasts against logits.
torch::Tensor MaskedSoftmax(const torch::Tensor& logits, const torch::Tensor& mask);

}  // namespace sage
