#include "sage_core/model/bf16_projection.h"

#include <immintrin.h>

#include <cstring>
#include <map>
#include <mutex>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace sage {
namespace {

struct CachedWeight {
  int64_t version = -1;
  int64_t n = 0, k = 0;
  std::vector<uint16_t> bf16;  // [n, k] row-major: the matmul's [k, n] weights in "ba" order
};

// RoundToBf16 with the AVX-512 BF16 conversion (round to nearest even, as RoundToBf16), 16 values
// per instruction; only called where CpuHasBf16Gemm() holds. The scalar loop is 20 % of a plan.
__attribute__((target("avx512f,avx512bf16"))) void RoundToBf16Native(const float* x, int64_t n,
                                                                     uint16_t* out) {
  int64_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256bh packed = _mm512_cvtneps_pbh(_mm512_loadu_ps(x + i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                        reinterpret_cast<const __m256i&>(packed));
  }
  RoundToBf16(x + i, n - i, out + i);
}

}  // namespace

struct Bf16Projections::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  std::mutex mutex;
  std::map<const void*, CachedWeight> weights;  // by the float32 weight's storage
  std::map<std::tuple<int64_t, int64_t, int64_t, bool>, dnnl::matmul> primitives;  // m, n, k, +=

  dnnl::matmul Primitive(int64_t m, int64_t n, int64_t k, bool accumulate) {
    const auto key = std::make_tuple(m, n, k, accumulate);
    auto it = primitives.find(key);
    if (it != primitives.end()) return it->second;
    using dt = dnnl::memory::data_type;
    using tag = dnnl::memory::format_tag;
    const dnnl::memory::desc src({m, k}, dt::bf16, tag::ab), weights({k, n}, dt::bf16, tag::ba),
        dst({m, n}, dt::f32, tag::ab);
    dnnl::primitive_attr attr;
    if (accumulate) {
      dnnl::post_ops ops;
      ops.append_sum(1.0f);
      attr.set_post_ops(ops);
    }
    const dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(src, weights, dst), attr, engine);
    return primitives.emplace(key, dnnl::matmul(pd)).first->second;
  }

  const uint16_t* Weight(const torch::Tensor& w) {
    CachedWeight& c = weights[w.data_ptr()];
    const auto version = static_cast<int64_t>(w._version());
    if (c.version != version || c.n != w.size(0) || c.k != w.size(1)) {
      const torch::Tensor contiguous = w.contiguous();
      c.n = w.size(0), c.k = w.size(1), c.version = version;
      c.bf16.resize(static_cast<size_t>(c.n * c.k));
      RoundToBf16(contiguous.data_ptr<float>(), c.n * c.k, c.bf16.data());
    }
    return c.bf16.data();
  }
};

Bf16Projections::Bf16Projections() : impl_(std::make_unique<Impl>()) {}
Bf16Projections::~Bf16Projections() = default;

void Bf16Projections::Apply(const torch::Tensor& weight, const float* in, int64_t m, float* out,
                            bool accumulate) {
  TORCH_CHECK(weight.dim() == 2 && weight.scalar_type() == torch::kFloat32 && weight.is_cpu(),
              "Bf16Projections: weight must be a float32 CPU matrix");
  const int64_t n = weight.size(0), k = weight.size(1);
  // Uninitialised (a std::vector would zero it first: a memset as long as the conversion).
  const torch::Tensor src_buffer = torch::empty({m * k}, torch::kInt16);
  auto* src = reinterpret_cast<uint16_t*>(src_buffer.data_ptr<int16_t>());
  RoundToBf16Native(in, m * k, src);
  dnnl::matmul primitive;
  const uint16_t* w = nullptr;
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    try {
      primitive = impl_->Primitive(m, n, k, accumulate);
    } catch (const dnnl::error& e) {
      throw std::runtime_error("oneDNN bf16 matmul rejected m " + std::to_string(m) + ", n " +
                               std::to_string(n) + ", k " + std::to_string(k) + ": " + e.what());
    }
    w = impl_->Weight(weight);
  }
  using dt = dnnl::memory::data_type;
  using tag = dnnl::memory::format_tag;
  const dnnl::engine& engine = impl_->engine;
  // oneDNN's memory objects only wrap the buffers; none is written but out.
  dnnl::memory src_mem({{m, k}, dt::bf16, tag::ab}, engine, src);
  dnnl::memory w_mem({{k, n}, dt::bf16, tag::ba}, engine, const_cast<uint16_t*>(w));
  dnnl::memory dst_mem({{m, n}, dt::f32, tag::ab}, engine, out);
  dnnl::stream stream(engine);
  primitive.execute(stream,
                    {{DNNL_ARG_SRC, src_mem}, {DNNL_ARG_WEIGHTS, w_mem}, {DNNL_ARG_DST, dst_mem}});
  stream.wait();
}

void RoundToBf16(const float* x, int64_t n, uint16_t* out) {
  for (int64_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &x[i], sizeof u);
    const bool nan = (u & 0x7fffffffu) > 0x7f800000u;
    const uint32_t rounded = (u + 0x7fffu + ((u >> 16) & 1u)) >> 16;
    out[i] = static_cast<uint16_t>(nan ? ((u >> 16) | 0x40u) : rounded);
  }
}

}  // namespace sage
