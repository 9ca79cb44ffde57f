#include "sage_core/model/batched_matmul.h"

#include <algorithm>
#include <vector>

#include "sage_core/model/sgemm.h"

namespace sage {
namespace {

// Whether a matrix view reads as a GEMM operand in place: row-major (adjacent columns) or the
// transpose of a row-major matrix (adjacent rows). A stride of a dimension of extent 1 is
// arbitrary in Torch; a zero stride (an expanded view) is neither.
bool IsRowMajor(const torch::Tensor& t) {
  return t.stride(-1) == 1 && (t.size(-2) == 1 || t.stride(-2) >= t.size(-1));
}
bool IsColumnMajor(const torch::Tensor& t) {
  return t.stride(-2) == 1 && (t.size(-1) == 1 || t.stride(-1) >= t.size(-2));
}

GemmOperand Operand(const torch::Tensor& t) {
  const int64_t rows = t.size(-2), cols = t.size(-1);
  if (IsRowMajor(t)) return {nullptr, false, std::max<int64_t>({t.stride(-2), cols, 1})};
  return {nullptr, true, std::max<int64_t>({t.stride(-1), rows, 1})};
}

bool TakesGemmPath(const torch::Tensor& a, const torch::Tensor& b) {
  if (!a.device().is_cpu() || !b.device().is_cpu()) return false;
  if (a.scalar_type() != torch::kFloat32 || b.scalar_type() != torch::kFloat32) return false;
  if (a.dim() < 2 || a.dim() != b.dim()) return false;
  const int64_t nd = a.dim();
  return a.sizes().slice(0, nd - 2) == b.sizes().slice(0, nd - 2) && a.size(-1) == b.size(-2);
}

torch::Tensor GemmBatchedMatmul(torch::Tensor a, torch::Tensor b, float alpha) {
  if (!IsRowMajor(a) && !IsColumnMajor(a)) a = a.contiguous();
  if (!IsRowMajor(b) && !IsColumnMajor(b)) b = b.contiguous();
  const int64_t nd = a.dim();
  const int64_t m = a.size(-2), k = a.size(-1), n = b.size(-1);
  std::vector<int64_t> out_sizes(a.sizes().begin(), a.sizes().end());
  out_sizes.back() = n;
  torch::Tensor c = torch::empty(out_sizes, a.options());
  if (c.numel() == 0) return c;
  if (k == 0) return c.zero_();

  GemmOperand oa = Operand(a), ob = Operand(b);
  const float* pa = a.data_ptr<float>();
  const float* pb = b.data_ptr<float>();
  float* pc = c.data_ptr<float>();
  const int64_t matrices = c.numel() / (m * n);
  // Odometer over the batch dimensions, moving the two operand offsets by their own strides.
  std::vector<int64_t> index(nd - 2, 0);
  int64_t offset_a = 0, offset_b = 0;
  for (int64_t i = 0; i < matrices; ++i) {
    oa.data = pa + offset_a;
    ob.data = pb + offset_b;
    Sgemm(m, n, k, alpha, oa, ob, 0.0f, pc + i * m * n, n);
    for (int64_t d = nd - 3; d >= 0; --d) {
      if (++index[d] < a.size(d)) {
        offset_a += a.stride(d);
        offset_b += b.stride(d);
        break;
      }
      offset_a -= a.stride(d) * (a.size(d) - 1);
      offset_b -= b.stride(d) * (b.size(d) - 1);
      index[d] = 0;
    }
  }
  return c;
}

// d(alpha AB)/dA = alpha G B^T and d(alpha AB)/dB = alpha A^T G, each again a batched product of
// the same kind.
class BatchedMatmulFunction : public torch::autograd::Function<BatchedMatmulFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b, double alpha) {
    ctx->save_for_backward({a, b});
    ctx->saved_data["alpha"] = alpha;
    return GemmBatchedMatmul(a, b, static_cast<float>(alpha));
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& g = grads[0];
    const auto alpha = static_cast<float>(ctx->saved_data["alpha"].toDouble());
    torch::Tensor grad_a, grad_b;
    if (ctx->needs_input_grad(0)) grad_a = GemmBatchedMatmul(g, saved[1].transpose(-1, -2), alpha);
    if (ctx->needs_input_grad(1)) grad_b = GemmBatchedMatmul(saved[0].transpose(-1, -2), g, alpha);
    return {grad_a, grad_b, torch::Tensor()};
  }
};

}  // namespace

torch::Tensor BatchedMatmul(const torch::Tensor& a, const torch::Tensor& b, double alpha) {
  RECORD_FUNCTION("sage::BatchedMatmul", std::vector<c10::IValue>({a, b}));
  if (!TakesGemmPath(a, b)) {
    return alpha == 1.0 ? torch::matmul(a, b) : torch::matmul(a, b).mul_(alpha);
  }
  if (torch::GradMode::is_enabled() && (a.requires_grad() || b.requires_grad())) {
    return BatchedMatmulFunction::apply(a, b, alpha);
  }
  return GemmBatchedMatmul(a, b, static_cast<float>(alpha));
}

}  // namespace sage
