#include "sage_core/model/attention.h"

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

}  // namespace sage
