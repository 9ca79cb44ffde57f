#include "sage_core/model/attention.h"

#include "sage_core/model/batched_matmul.h"

namespace sage {

torch::Tensor MaskBias(const torch::Tensor& mask) {
  return torch::zeros(mask.sizes(),
                      torch::TensorOptions().dtype(torch::kFloat32).device(mask.device()))
      .masked_fill_(mask.logical_not(), kMaskedLogit);
}

torch::Tensor MaskedSoftmax(const torch::Tensor& logits, const torch::Tensor& mask) {
  const torch::Tensor allowed = mask.to(logits.scalar_type());
  return torch::softmax(logits.masked_fill(mask.logical_not(), kMaskedLogit), -1) * allowed;
}

torch::Tensor AttendOverKeyRows(const torch::Tensor& k, const torch::Tensor& q_t,
                                const torch::Tensor& v, const torch::Tensor& key_bias,
                                double scale) {
  torch::Tensor logits = BatchedMatmul(k, q_t, scale);
  if (key_bias.defined()) logits = logits + key_bias;
  return BatchedMatmul(torch::softmax(logits, -2).transpose(-1, -2), v);
}

}  // namespace sage
