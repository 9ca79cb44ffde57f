#include "sage_core/model/fast_linear.h"

#include <algorithm>
#include <vector>

#include "sage_core/model/sgemm.h"

namespace sage {
namespace {

// x [rows, in] (contiguous) times weight [out, in]^T, plus bias [out] when defined.
torch::Tensor GemmLinear(const torch::Tensor& x, const torch::Tensor& weight,
                         const torch::Tensor& bias) {
  const int64_t rows = x.size(0), in = x.size(1), out = weight.size(0);
  torch::Tensor y = torch::empty({rows, out}, x.options());
  if (rows == 0 || out == 0) return y;
  if (in == 0) return bias.defined() ? y.copy_(bias.expand({rows, out})) : y.zero_();
  const torch::Tensor w = weight.contiguous();
  Sgemm(rows, out, in, 1.0f, {x.data_ptr<float>(), false, in}, {w.data_ptr<float>(), true, in},
        0.0f, y.data_ptr<float>(), out);
  // The bias afterwards rather than as C with beta = 1: copying the expanded bias into a fresh
  // [2160, 256] buffer took up to 5 ms here (TensorIterator), the in-place add 0.1 ms.
  if (bias.defined()) y.add_(bias);
  return y;
}

// Plain matrix products for the backward pass: a [m, k] times b [k, n], either possibly a
// transposed view.
torch::Tensor GemmProduct(const torch::Tensor& a, const torch::Tensor& b) {
  const auto operand = [](const torch::Tensor& t) -> GemmOperand {
    if (t.stride(1) == 1 && (t.size(0) == 1 || t.stride(0) >= t.size(1))) {
      return {t.data_ptr<float>(), false, std::max<int64_t>({t.stride(0), t.size(1), 1})};
    }
    return {t.data_ptr<float>(), true, std::max<int64_t>({t.stride(1), t.size(0), 1})};
  };
  // Only the backward pass calls this, with contiguous tensors or their transposes.
  const torch::Tensor& ca = a;
  const torch::Tensor& cb = b;
  torch::Tensor c = torch::empty({a.size(0), b.size(1)}, a.options());
  if (c.numel() == 0) return c;
  if (a.size(1) == 0) return c.zero_();
  Sgemm(a.size(0), b.size(1), a.size(1), 1.0f, operand(ca), operand(cb), 0.0f, c.data_ptr<float>(),
        b.size(1));
  return c;
}

class LinearFunction : public torch::autograd::Function<LinearFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias) {
    ctx->save_for_backward({x, weight});
    ctx->saved_data["has_bias"] = bias.defined();
    return GemmLinear(x, weight, bias);
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor g = grads[0].contiguous();
    torch::Tensor grad_x, grad_w, grad_b;
    if (ctx->needs_input_grad(0)) grad_x = GemmProduct(g, saved[1].contiguous());
    if (ctx->needs_input_grad(1)) grad_w = GemmProduct(g.t(), saved[0]);
    if (ctx->needs_input_grad(2) && ctx->saved_data["has_bias"].toBool()) grad_b = g.sum(0);
    return {grad_x, grad_w, grad_b};
  }
};

}  // namespace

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
  const torch::Tensor rows = x.contiguous().view({-1, x.size(-1)});
  const bool differentiable =
      torch::GradMode::is_enabled() &&
      (x.requires_grad() || weight.requires_grad() || (bias.defined() && bias.requires_grad()));
  const torch::Tensor y =
      differentiable ? LinearFunction::apply(rows, weight, bias) : GemmLinear(rows, weight, bias);
  return y.view(out_sizes);
}

}  // namespace sage
