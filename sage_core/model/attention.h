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

// Scaled dot-product attention softmax(scale q k^T + key_bias) v with the logits laid out
// [..., keys, queries] and normalised over the keys (dim -2): LibTorch's CPU softmax over a last
// dimension of 9-20 keys ran 2-4x slower than over a leading one with the queries contiguous.
// k [..., Lk, d], q_t [..., d, Lq] (the queries transposed), v [..., Lk, dv]; key_bias (may be
// undefined) broadcasts against [..., Lk, Lq]. Returns [..., Lq, dv].
torch::Tensor AttendOverKeyRows(const torch::Tensor& k, const torch::Tensor& q_t,
                                const torch::Tensor& v, const torch::Tensor& key_bias,
                                double scale);

}  // namespace sage
