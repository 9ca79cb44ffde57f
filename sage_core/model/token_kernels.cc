#include "sage_core/model/token_kernels.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

// The hot loops are compiled for AVX-512 and AVX2 as well as the baseline and picked at load
// time (GCC function multi-versioning): the project's binaries target plain x86-64.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define SAGE_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SAGE_VECTOR_CLONES
#endif
// Helpers on vector values are always inlined into the clones, so they never cross a call
// boundary whose vector calling convention would differ between clones.
#define SAGE_ALWAYS_INLINE inline __attribute__((always_inline))

namespace sage {
namespace {

// Sixteen floats as one value (GCC vector extension): one AVX-512 register, two AVX2 or four SSE
// registers, whichever the clone targets; aligned like a float and allowed to alias floats, so
// any float buffer holds them.
typedef float Lanes __attribute__((vector_size(64), aligned(4), may_alias));
typedef int32_t IntLanes __attribute__((vector_size(64), aligned(4)));
constexpr int kLanes = 16;

SAGE_ALWAYS_INLINE Lanes Broadcast(float x) { return Lanes{} + x; }

SAGE_ALWAYS_INLINE float HorizontalSum(Lanes x) {
  float sum = 0.0f;
  for (int l = 0; l < kLanes; ++l) sum += x[l];
  return sum;
}

// exp(x) for x <= 0 (a softmax after its maximum is subtracted, erf's exp(-x^2)) on every lane,
// branch-free: Cephes' expf reduction and polynomial, within 2 ulp; below -87 it returns a tiny
// normal number instead of underflowing.
SAGE_ALWAYS_INLINE Lanes ExpNonPositive(Lanes x) {
  const Lanes lo = Broadcast(-87.0f);
  x = x < lo ? lo : x;
  // Truncating t - 0.5 rounds t = x log2(e) <= 0 to the nearest integer.
  const IntLanes n = __builtin_convertvector(x * 1.44269504088896341f - 0.5f, IntLanes);
  const Lanes nf = __builtin_convertvector(n, Lanes);
  const Lanes r = (x - nf * 0.693359375f) + nf * 2.12194440e-4f;
  Lanes p = Broadcast(1.9875691500e-4f);
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const Lanes e = p * (r * r) + r + 1.0f;
  const IntLanes scale_bits = (n + 127) << 23;
  Lanes scale;
  std::memcpy(&scale, &scale_bits, sizeof scale);
  return e * scale;
}

// GELU(x) = x / 2 (1 + erf(x / sqrt 2)) on every lane, with Abramowitz and Stegun's 7.1.26 erf
// (absolute error 1.5e-7), the approximation LibTorch's own vectorised GELU uses.
SAGE_ALWAYS_INLINE Lanes Gelu(Lanes x) {
  const Lanes z = x * 0.70710678118654752f;
  const Lanes a = z < 0.0f ? -z : z;
  const Lanes t = 1.0f / (1.0f + 0.3275911f * a);
  Lanes p = Broadcast(1.061405429f);
  p = p * t - 1.453152027f;
  p = p * t + 1.421413741f;
  p = p * t - 0.284496736f;
  p = p * t + 0.254829592f;
  const Lanes erf_abs = 1.0f - p * t * ExpNonPositive(-a * a);
  return 0.5f * x * (1.0f + (z < 0.0f ? -erf_abs : erf_abs));
}

SAGE_ALWAYS_INLINE Lanes Load(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
SAGE_ALWAYS_INLINE void Store(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

// Rows [begin, end); d is a multiple of 16.
SAGE_VECTOR_CLONES
void LayerNormRange(float* x, int64_t begin, int64_t end, int64_t d, const float* x_bias,
                    const float* gamma, const float* beta, float eps, float* out) {
  const int64_t chunks = d / kLanes;
  const float inv_d = 1.0f / static_cast<float>(d);
  for (int64_t r = begin; r < end; ++r) {
    float* row = x + r * d;
    if (x_bias) {
      for (int64_t c = 0; c < chunks; ++c)
        Store(row + c * kLanes, Load(row + c * kLanes) + Load(x_bias + c * kLanes));
    }
    Lanes sum = Lanes{};
    for (int64_t c = 0; c < chunks; ++c) sum += Load(row + c * kLanes);
    const float mean = HorizontalSum(sum) * inv_d;
    Lanes sq = Lanes{};
    for (int64_t c = 0; c < chunks; ++c) {
      const Lanes centred = Load(row + c * kLanes) - mean;
      sq += centred * centred;
    }
    const float rstd = 1.0f / std::sqrt(HorizontalSum(sq) * inv_d + eps);
    float* o = out + r * d;
    for (int64_t c = 0; c < chunks; ++c) {
      const Lanes centred = Load(row + c * kLanes) - mean;
      Store(o + c * kLanes, centred * rstd * Load(gamma + c * kLanes) + Load(beta + c * kLanes));
    }
  }
}

// The same for any width, one float at a time.
void LayerNormRangeScalar(float* x, int64_t begin, int64_t end, int64_t d, const float* x_bias,
                          const float* gamma, const float* beta, float eps, float* out) {
  for (int64_t r = begin; r < end; ++r) {
    float* row = x + r * d;
    if (x_bias) {
      for (int64_t i = 0; i < d; ++i) row[i] += x_bias[i];
    }
    double sum = 0.0, sq = 0.0;
    for (int64_t i = 0; i < d; ++i) sum += row[i];
    const double mean = sum / static_cast<double>(d);
    for (int64_t i = 0; i < d; ++i) sq += (row[i] - mean) * (row[i] - mean);
    const auto rstd = static_cast<float>(1.0 / std::sqrt(sq / static_cast<double>(d) + eps));
    float* o = out + r * d;
    for (int64_t i = 0; i < d; ++i) {
      o[i] = (row[i] - static_cast<float>(mean)) * rstd * gamma[i] + beta[i];
    }
  }
}

SAGE_VECTOR_CLONES
void AddBiasRange(float* y, int64_t begin, int64_t end, int64_t n, const float* bias) {
  for (int64_t r = begin; r < end; ++r) {
    float* row = y + r * n;
    for (int64_t i = 0; i < n; ++i) row[i] += bias[i];
  }
}

// Rows [begin, end); n is a multiple of 16.
SAGE_VECTOR_CLONES
void AddBiasGeluRange(float* y, int64_t begin, int64_t end, int64_t n, const float* bias) {
  for (int64_t r = begin; r < end; ++r) {
    float* row = y + r * n;
    for (int64_t c = 0; c < n; c += kLanes) Store(row + c, Gelu(Load(row + c) + Load(bias + c)));
  }
}

// Problems [begin, end) of `p` (index = (o1 * outer2 + o2) * heads + h), 16 queries at a time,
// one query per lane: every step is a vector operation over the lanes (logits as multiply-adds
// of broadcast key elements with the transposed queries, max, exp, sum, the weighted values),
// where a loop over one query's 9-20 keys was bound by the latency of short scalar chains.
// kDh is the head width when known at compile time (0: p.head_dim at run time).
template <int kDh>
SAGE_VECTOR_CLONES void AttendRange(const SmallAttention& p, int64_t begin, int64_t end,
                                    std::vector<float>& scratch) {
  const int64_t Lq = p.queries, Lk = p.keys, dh = kDh > 0 ? kDh : p.head_dim;
  scratch.resize(static_cast<size_t>((2 * dh + Lk) * kLanes));
  Lanes* logits = reinterpret_cast<Lanes*>(scratch.data());  // [Lk]
  // [dh] each: the scaled queries and the unnormalised outputs, transposed; local (registers)
  // when the width is known.
  Lanes local_qt[kDh > 0 ? kDh : 1], local_ot[kDh > 0 ? kDh : 1];
  Lanes* qt = kDh > 0 ? local_qt : logits + Lk;
  Lanes* ot = kDh > 0 ? local_ot : logits + Lk + dh;
  for (int64_t g = begin; g < end; ++g) {
    const int64_t h = g % p.heads, o2 = (g / p.heads) % p.outer2, o1 = g / (p.heads * p.outer2);
    const float* key_bias = p.key_bias ? p.key_bias + o1 * Lk : nullptr;
    const float* q_bias = p.q_bias ? p.q_bias + h * dh : nullptr;
    const float* v_bias = p.v_bias ? p.v_bias + h * dh : nullptr;
    for (int64_t i0 = 0; i0 < Lq; i0 += kLanes) {
      const int64_t lanes = std::min<int64_t>(kLanes, Lq - i0);
      for (int64_t c = 0; c < dh; ++c) qt[c] = Lanes{};
      for (int64_t l = 0; l < lanes; ++l) {
        const float* q = p.q + p.q_layout.Offset(o1, o2, h, i0 + l);
        for (int64_t c = 0; c < dh; ++c) qt[c][l] = (q[c] + (q_bias ? q_bias[c] : 0.0f)) * p.scale;
      }
      for (int64_t j = 0; j < Lk; ++j) {
        const float* k = p.k + p.k_layout.Offset(o1, o2, h, j);
        Lanes acc = Broadcast(key_bias ? key_bias[j] : 0.0f);
        for (int64_t c = 0; c < dh; ++c) acc += k[c] * qt[c];
        logits[j] = acc;
      }
      Lanes max = Lk > 0 ? logits[0] : Lanes{}, sum = Lanes{};
      for (int64_t j = 1; j < Lk; ++j) max = logits[j] > max ? logits[j] : max;
      for (int64_t j = 0; j < Lk; ++j) {
        logits[j] = ExpNonPositive(logits[j] - max);
        sum += logits[j];
      }
      for (int64_t c = 0; c < dh; ++c) ot[c] = Lanes{};
      for (int64_t j = 0; j < Lk; ++j) {
        const float* v = p.v + p.v_layout.Offset(o1, o2, h, j);
        const Lanes w = logits[j];
        for (int64_t c = 0; c < dh; ++c) ot[c] += v[c] * w;
      }
      for (int64_t l = 0; l < lanes; ++l) {
        float* o = p.out + p.out_layout.Offset(o1, o2, h, i0 + l);
        if (Lk == 0) {
          for (int64_t c = 0; c < dh; ++c) o[c] = 0.0f;
          continue;
        }
        const float inv = 1.0f / sum[l];
        for (int64_t c = 0; c < dh; ++c) o[c] = ot[c][l] * inv + (v_bias ? v_bias[c] : 0.0f);
      }
    }
  }
}

// Rows per parallel task: enough work that OpenMP's fork costs little.
int64_t Grain(int64_t work_per_row) {
  return std::max<int64_t>(1, 32768 / std::max<int64_t>(1, work_per_row));
}

}  // namespace

void LayerNormRows(float* x, int64_t rows, int64_t d, const float* x_bias, const float* gamma,
                   const float* beta, float eps, float* out) {
  at::parallel_for(0, rows, Grain(4 * d), [&](int64_t begin, int64_t end) {
    if (d % kLanes == 0) {
      LayerNormRange(x, begin, end, d, x_bias, gamma, beta, eps, out);
    } else {
      LayerNormRangeScalar(x, begin, end, d, x_bias, gamma, beta, eps, out);
    }
  });
}

void AddBiasRows(float* y, int64_t rows, int64_t n, const float* bias) {
  at::parallel_for(0, rows, Grain(n),
                   [&](int64_t begin, int64_t end) { AddBiasRange(y, begin, end, n, bias); });
}

void AddBiasGeluRows(float* y, int64_t rows, int64_t n, const float* bias) {
  if (n % kLanes != 0) {
    // Widths that are not a multiple of 16 never occur in the model (ffn_mult * d); keep them
    // exact rather than fast.
    for (int64_t i = 0; i < rows * n; ++i) {
      const double v = static_cast<double>(y[i]) + bias[i % n];
      y[i] = static_cast<float>(0.5 * v * (1.0 + std::erf(v / std::sqrt(2.0))));
    }
    return;
  }
  at::parallel_for(0, rows, Grain(16 * n),
                   [&](int64_t begin, int64_t end) { AddBiasGeluRange(y, begin, end, n, bias); });
}

void AttendSmall(const SmallAttention& p) {
  if (p.queries <= 0) return;
  const int64_t problems = p.outer1 * p.outer2 * p.heads;
  const int64_t work = p.queries * p.keys * (2 * p.head_dim + 8);
  at::parallel_for(0, problems, Grain(work), [&](int64_t begin, int64_t end) {
    std::vector<float> scratch;
    switch (p.head_dim) {
      case 8:
        return AttendRange<8>(p, begin, end, scratch);
      case 16:
        return AttendRange<16>(p, begin, end, scratch);
      case 32:
        return AttendRange<32>(p, begin, end, scratch);
      default:
        return AttendRange<0>(p, begin, end, scratch);
    }
  });
}

}  // namespace sage
