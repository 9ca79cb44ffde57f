// Batched products of many small matrices (attention over 12 steps or a few agents) on the CPU.
// LibTorch 1.13's CPU bmm pays about 2.5 us of dispatch per matrix; this calls the GEMM directly.
#pragma once

#include <torch/torch.h>

namespace sage {

// alpha * a [..., M, K] times b [..., K, N] -> [..., M, N], with identical (possibly no) batch
// dimensions; equal to alpha * torch::matmul(a, b) up to float rounding, and differentiable.
// Strided views whose matrices have a unit stride in either of their last two dimensions (a
// permuted slice of a packed QKV projection, a transpose) are read in place, without a copy.
// Float32 CPU tensors take the direct GEMM path; anything else (CUDA, other dtypes,
// broadcasting) goes to torch::matmul.
torch::Tensor BatchedMatmul(const torch::Tensor& a, const torch::Tensor& b, double alpha = 1.0);

}  // namespace sage
