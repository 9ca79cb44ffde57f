// Row-major token projections out = in W^T with bf16 inputs and float32 accumulation (oneDNN's
// AMX or AVX-512 BF16 matmul): the sampler's bf16 path, 2-3x the float32 GEMM on such CPUs.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>

namespace sage {

// Caches, per weight tensor, its bf16 copy (remade when the tensor's version changes, i.e. after
// an optimiser step) and one oneDNN primitive per row count. Thread-safe; one per layer.
class Bf16Projections {
 public:
  Bf16Projections();
  ~Bf16Projections();
  Bf16Projections(const Bf16Projections&) = delete;
  Bf16Projections& operator=(const Bf16Projections&) = delete;

  // out [m, n] = in [m, k] weight^T, or out += that when `accumulate`; weight: float32 [n, k] on
  // the CPU (any strides). Throws std::runtime_error when oneDNN rejects the shapes.
  void Apply(const torch::Tensor& weight, const float* in, int64_t m, float* out, bool accumulate);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// x rounded to the nearest bf16 (ties to even; NaN stays NaN), n values.
void RoundToBf16(const float* x, int64_t n, uint16_t* out);

}  // namespace sage
