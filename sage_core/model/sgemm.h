// Row-major single-precision GEMM on the CPU through oneDNN (the library LibTorch itself loads):
// its JIT kernels use the widest vector unit present and keep their speed on tall token matrices.
#pragma once

#include <cstdint>

namespace sage {

// How one operand is read: transposed or not, and its row stride (leading dimension).
struct GemmOperand {
  const float* data = nullptr;
  bool transposed = false;
  int64_t ld = 0;
};

// C[m x n] = alpha * op(A)[m x k] op(B)[k x n] + beta * C, row-major, with C's row stride ldc.
// Throws std::runtime_error when oneDNN rejects the arguments.
void Sgemm(int64_t m, int64_t n, int64_t k, float alpha, const GemmOperand& a, const GemmOperand& b,
           float beta, float* c, int64_t ldc);

}  // namespace sage
