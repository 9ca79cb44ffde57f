// Fused inference kernels over the denoiser's token rows on the CPU: LayerNorm, bias adds and
// small-group attention, one pass each, where LibTorch 1.13 dispatches several unfused kernels.
#pragma once

#include <cstdint>

namespace sage {

// For each of `rows` rows of width d: x[r] += x_bias (in place; x_bias may be null: the bias
// of the projection that produced x, added on the way), then
// out[r] = (x[r] - mean) / sqrt(var + eps) * gamma + beta. out may equal x.
void LayerNormRows(float* x, int64_t rows, int64_t d, const float* x_bias, const float* gamma,
                   const float* beta, float eps, float* out);

// y[r] += bias for each of `rows` rows of width n.
void AddBiasRows(float* y, int64_t rows, int64_t n, const float* bias);

// y[r] = GELU(y[r] + bias), the exact (erf) GELU to within 2e-7 of its value.
void AddBiasGeluRows(float* y, int64_t rows, int64_t n, const float* bias);

// Where the vectors of one attention operand lie in its buffer: the vector of (outer indices o1,
// o2, head h, position p) starts at o1 * outer1 + o2 * outer2 + h * head + p * position and holds
// head_dim contiguous floats.
struct VectorLayout {
  int64_t outer1 = 0, outer2 = 0, head = 0, position = 0;
  int64_t Offset(int64_t o1, int64_t o2, int64_t h, int64_t p) const {
    return o1 * outer1 + o2 * outer2 + h * head + p * position;
  }
};

// Many independent attention problems, one per (o1 < outer1, o2 < outer2, h < heads):
// out_i = sum_j softmax_j(scale (q_i + q_bias) . k_j + key_bias[o1 * keys + j]) (v_j + v_bias)
// over `keys` keys, for each of `queries` queries, with q_bias and v_bias the head's slices of
// the projection biases (h * head_dim on). The keys' projection bias needs no term: it adds the
// same logit to every key of a query, which the softmax cancels. Null pointers are absent
// biases; key_bias masks keys (a query whose keys are all masked averages them, as a softmax
// over equal finite logits does); with no keys the output is zero.
struct SmallAttention {
  int64_t outer1 = 1, outer2 = 1, heads = 1, queries = 0, keys = 0, head_dim = 0;
  float scale = 1.0f;
  const float *q = nullptr, *k = nullptr, *v = nullptr;
  VectorLayout q_layout, k_layout, v_layout;
  const float *q_bias = nullptr, *v_bias = nullptr;
  const float* key_bias = nullptr;
  float* out = nullptr;
  VectorLayout out_layout;
};
void AttendSmall(const SmallAttention& problem);

}  // namespace sage
