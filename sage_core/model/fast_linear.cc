#include "sage_core/model/fast_linear.h"

#include <vector>

#include "sage_core/model/batched_matmul.h"

namespace sage {

torch::Tensor ApplyLinear(torch::nn::LinearImpl& layer, const torch::Tensor& x) {
  RECORD_FUNCTION("sage::ApplyLinear", std::vector<c10::IValue>({x}));
  const torch::Tensor& weight = layer.weight;
  const torch::Tensor& bias = layer.bias;
  if (!x.device().is_cpu() || x.scalar_type() != torch::kFloat32 || !weight.device().is_cpu() ||
      weight.scalar_type() != torch::kFloat32 || x.dim() == 0 || x.size(-1) != weight.size(1)) {
    return layer.forward(x);
  }
  std::vector<int64_t> out_sizes(x.sizes().begin(), x.sizes().end());
  out_sizes.back() = weight.size(0);
  // x [rows, in] times weight^T (a column-major view, read in place); BatchedMatmul carries the
  // gradients of both.
  torch::Tensor y = BatchedMatmul(x.reshape({-1, x.size(-1)}), weight.t());
  // The bias afterwards rather than as the GEMM's C with beta = 1: copying the expanded bias into
  // a fresh [2160, 256] buffer took up to 5 ms here (TensorIterator), the in-place add 0.1 ms.
  if (bias.defined()) y = torch::GradMode::is_enabled() ? y + bias : y.add_(bias);
  return y.view(out_sizes);
}

}  // namespace sage
