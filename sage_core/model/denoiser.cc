#include "sage_core/model/denoiser.h"

#include <cmath>

#include "sage_core/model/attention.h"
#include "sage_core/model/fast_linear.h"
#include "sage_core/model/sgemm.h"
#include "sage_core/model/token_kernels.h"
#include "sage_core/observation.h"

namespace sage {
namespace {

torch::nn::LayerNorm Norm(int64_t d) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({d}));
}

torch::Tensor RepeatRows(const torch::Tensor& t, int64_t times) {
  std::vector<int64_t> reps(t.dim(), 1);
  reps[0] = times;
  return t.repeat(reps);
}

}  // namespace

DenoiserContext DenoiserContext::Repeat(int64_t times) const {
  DenoiserContext out;
  for (const auto& k : keys) out.keys.push_back(RepeatRows(k, times));
  for (const auto& v : values) out.values.push_back(RepeatRows(v, times));
  if (context_bias.defined()) out.context_bias = RepeatRows(context_bias, times);
  out.own_tokens = RepeatRows(own_tokens, times);
  out.agent_role = RepeatRows(agent_role, times);
  if (agent_bias.defined()) out.agent_bias = RepeatRows(agent_bias, times);
  out.precision = precision;
  return out;
}

DenoiserLayerImpl::DenoiserLayerImpl(const DenoiserConfig& config, int64_t context_dim)
    : d_(config.d), heads_(config.heads), head_dim_(config.d / config.heads) {
  norm_time_ = register_module("norm_time", Norm(d_));
  norm_agent_ = register_module("norm_agent", Norm(d_));
  norm_cross_ = register_module("norm_cross", Norm(d_));
  norm_ffn_ = register_module("norm_ffn", Norm(d_));
  qkv_time_ = register_module("qkv_time", torch::nn::Linear(d_, 3 * d_));
  out_time_ = register_module("out_time", torch::nn::Linear(d_, d_));
  qkv_agent_ = register_module("qkv_agent", torch::nn::Linear(d_, 3 * d_));
  out_agent_ = register_module("out_agent", torch::nn::Linear(d_, d_));
  q_cross_ = register_module("q_cross", torch::nn::Linear(d_, d_));
  kv_cross_ = register_module("kv_cross", torch::nn::Linear(context_dim, 2 * d_));
  out_cross_ = register_module("out_cross", torch::nn::Linear(d_, d_));
  ffn_ = register_module(
      "ffn", torch::nn::Sequential(torch::nn::Linear(d_, config.ffn_mult * d_), torch::nn::GELU(),
                                   torch::nn::Linear(config.ffn_mult * d_, d_)));
  ffn_in_ = torch::nn::Linear(ffn_->ptr<torch::nn::LinearImpl>(0));
  ffn_out_ = torch::nn::Linear(ffn_->ptr<torch::nn::LinearImpl>(2));
}

std::pair<torch::Tensor, torch::Tensor> DenoiserLayerImpl::ContextKeysValues(
    const torch::Tensor& tokens) {
  const int64_t N = tokens.size(0), M = tokens.size(1);
  const torch::Tensor kv = ApplyLinear(*kv_cross_, tokens).view({N, M, 2, heads_, head_dim_});
  return {kv.select(2, 0).permute({0, 2, 1, 3}).contiguous(),
          kv.select(2, 1).permute({0, 2, 1, 3}).contiguous()};
}

torch::Tensor DenoiserLayerImpl::forward(const torch::Tensor& x_in,
                                         const torch::Tensor& context_keys,
                                         const torch::Tensor& context_values,
                                         const DenoiserContext& context) {
  const auto fusable = [](const torch::Tensor& t) {
    return !t.defined() || (t.device().is_cpu() && t.scalar_type() == torch::kFloat32);
  };
  if (!torch::GradMode::is_enabled() && fusable(x_in) && fusable(qkv_time_->weight) &&
      fusable(context_keys) && fusable(context_values) && fusable(context.agent_bias) &&
      fusable(context.context_bias)) {
    return ForwardFused(x_in, context_keys, context_values, context);
  }
  const int64_t N = x_in.size(0), A = x_in.size(1), T = x_in.size(2);
  const int64_t H = heads_, dh = head_dim_;
  const double scale = 1.0 / std::sqrt(static_cast<double>(dh));
  torch::Tensor x = x_in;

  // The scale rides on the GEMM's alpha inside AttendOverKeyRows.
  {  // Temporal self-attention within each agent's sequence.
    const torch::Tensor qkv = ApplyLinear(*qkv_time_, norm_time_(x)).view({N, A, T, 3, H, dh});
    const torch::Tensor q_t = qkv.select(3, 0).permute({0, 1, 3, 4, 2});  // [N,A,H,dh,T]
    const torch::Tensor k = qkv.select(3, 1).permute({0, 1, 3, 2, 4});    // [N,A,H,T,dh]
    const torch::Tensor v = qkv.select(3, 2).permute({0, 1, 3, 2, 4});
    const torch::Tensor o = AttendOverKeyRows(k, q_t, v, torch::Tensor(), scale)
                                .permute({0, 1, 3, 2, 4})
                                .reshape({N, A, T, d_});
    x = x + ApplyLinear(*out_time_, o);
  }
  {  // Agent-wise attention across agents at the same step; padded agents are no keys.
    const torch::Tensor qkv = ApplyLinear(*qkv_agent_, norm_agent_(x)).view({N, A, T, 3, H, dh});
    const torch::Tensor q_t = qkv.select(3, 0).permute({0, 2, 3, 4, 1});  // [N,T,H,dh,A]
    const torch::Tensor k = qkv.select(3, 1).permute({0, 2, 3, 1, 4});    // [N,T,H,A,dh]
    const torch::Tensor v = qkv.select(3, 2).permute({0, 2, 3, 1, 4});
    const torch::Tensor o = AttendOverKeyRows(k, q_t, v, context.agent_bias, scale)
                                .permute({0, 3, 1, 2, 4})
                                .reshape({N, A, T, d_});
    x = x + ApplyLinear(*out_agent_, o);
  }
  {                            // Cross-attention of every token to the context tokens C_ctx.
    const torch::Tensor q_t =  // [N,H,dh,A*T]
        ApplyLinear(*q_cross_, norm_cross_(x)).view({N, A * T, H, dh}).permute({0, 2, 3, 1});
    const torch::Tensor o =
        AttendOverKeyRows(context_keys, q_t, context_values, context.context_bias, scale)
            .permute({0, 2, 1, 3})
            .reshape({N, A, T, d_});
    x = x + ApplyLinear(*out_cross_, o);
  }
  const torch::Tensor hidden = torch::gelu(ApplyLinear(*ffn_in_, norm_ffn_(x)));
  return x + ApplyLinear(*ffn_out_, hidden);
}

torch::Tensor DenoiserLayerImpl::ForwardFused(const torch::Tensor& x_in,
                                              const torch::Tensor& context_keys,
                                              const torch::Tensor& context_values,
                                              const DenoiserContext& context) {
  const int64_t N = x_in.size(0), A = x_in.size(1), T = x_in.size(2);
  const int64_t d = d_, H = heads_, dh = head_dim_, R = N * A * T;
  const int64_t F = ffn_in_->weight.size(0), M = context_keys.size(2);
  const auto scale = static_cast<float>(1.0 / std::sqrt(static_cast<double>(dh)));
  torch::Tensor x = x_in.clone(at::MemoryFormat::Contiguous);  // the residual stream, in place
  const auto options = x.options();
  torch::Tensor normed = torch::empty({R, d}, options), attended = torch::empty({R, d}, options);
  torch::Tensor projected = torch::empty({R, 3 * d}, options),
                hidden = torch::empty({R, F}, options);
  float* px = x.data_ptr<float>();
  float* pn = normed.data_ptr<float>();
  float* pa = attended.data_ptr<float>();
  float* pp = projected.data_ptr<float>();

  // Projections are bare GEMMs; their biases are added where the result is next read: the
  // query and value biases inside the attention, a residual projection's bias by the next
  // LayerNorm, the last one explicitly.
  auto norm = [&](torch::nn::LayerNormImpl& ln, const torch::Tensor& pending_bias) {
    LayerNormRows(px, R, d, pending_bias.defined() ? pending_bias.data_ptr<float>() : nullptr,
                  ln.weight.data_ptr<float>(), ln.bias.data_ptr<float>(),
                  static_cast<float>(ln.options.eps()), pn);
  };
  // out [R, n] = in [R, k] W^T, or out += in W^T when `residual`.
  const bool bf16 = context.precision == GemmPrecision::kBfloat16;
  auto project = [&](torch::nn::LinearImpl& layer, const float* in, float* out, bool residual) {
    if (bf16) return bf16_.Apply(layer.weight, in, R, out, residual);
    const torch::Tensor w = layer.weight.contiguous();  // [n, k], row-major
    const int64_t n = w.size(0), k = w.size(1);
    Sgemm(R, n, k, 1.0f, {in, false, k}, {w.data_ptr<float>(), true, k}, residual ? 1.0f : 0.0f,
          out, n);
  };
  // Every projection of the layer is constructed with a bias.
  auto bias_of = [](torch::nn::LinearImpl& layer) { return layer.bias.contiguous(); };
  auto ptr = [](const torch::Tensor& t, int64_t offset) {
    return t.defined() ? t.data_ptr<float>() + offset : nullptr;
  };
  const torch::Tensor agent_bias =
      context.agent_bias.defined() ? context.agent_bias.contiguous() : torch::Tensor();
  const torch::Tensor context_bias =
      context.context_bias.defined() ? context.context_bias.contiguous() : torch::Tensor();
  const torch::Tensor keys = context_keys.contiguous(), values = context_values.contiguous();
  const torch::Tensor qkv_time_bias = bias_of(*qkv_time_), qkv_agent_bias = bias_of(*qkv_agent_);
  const torch::Tensor q_cross_bias = bias_of(*q_cross_);

  // Token (n, a, t) is row (n * A + a) * T + t; head h of a row is channels [h dh, (h + 1) dh).
  const int64_t row3 = 3 * d;
  SmallAttention time;  // per (n, a, head) over the T steps
  time.outer1 = N, time.outer2 = A, time.heads = H, time.queries = T, time.keys = T;
  time.head_dim = dh, time.scale = scale;
  time.q = pp, time.k = pp + d, time.v = pp + 2 * d, time.out = pa;
  time.q_layout = time.k_layout = time.v_layout = {A * T * row3, T * row3, dh, row3};
  time.q_bias = ptr(qkv_time_bias, 0), time.v_bias = ptr(qkv_time_bias, 2 * d);
  time.out_layout = {A * T * d, T * d, dh, d};

  SmallAttention agents = time;  // per (n, t, head) over the A agents
  agents.outer2 = T, agents.queries = A, agents.keys = A;
  agents.q_layout = agents.k_layout = agents.v_layout = {A * T * row3, row3, dh, T * row3};
  agents.q_bias = ptr(qkv_agent_bias, 0), agents.v_bias = ptr(qkv_agent_bias, 2 * d);
  agents.key_bias = ptr(agent_bias, 0);
  agents.out_layout = {A * T * d, d, dh, T * d};

  SmallAttention cross = time;  // per (n, head): every token to the M context tokens
  cross.outer2 = 1, cross.queries = A * T, cross.keys = M;
  cross.q_layout = {A * T * d, 0, dh, d};  // the query projection, rows of width d
  cross.k = keys.data_ptr<float>(), cross.v = values.data_ptr<float>();
  cross.k_layout = cross.v_layout = {H * M * dh, 0, M * dh, dh};
  cross.q_bias = ptr(q_cross_bias, 0), cross.v_bias = nullptr;  // K/V carry their biases
  cross.key_bias = ptr(context_bias, 0);
  cross.out_layout = {A * T * d, 0, dh, d};

  norm(*norm_time_, torch::Tensor());
  project(*qkv_time_, pn, pp, false);
  AttendSmall(time);
  project(*out_time_, pa, px, true);

  norm(*norm_agent_, bias_of(*out_time_));
  project(*qkv_agent_, pn, pp, false);
  AttendSmall(agents);
  project(*out_agent_, pa, px, true);

  norm(*norm_cross_, bias_of(*out_agent_));
  project(*q_cross_, pn, pp, false);
  AttendSmall(cross);
  project(*out_cross_, pa, px, true);

  norm(*norm_ffn_, bias_of(*out_cross_));
  float* ph = hidden.data_ptr<float>();
  project(*ffn_in_, pn, ph, false);
  AddBiasGeluRows(ph, R, F, bias_of(*ffn_in_).data_ptr<float>());
  project(*ffn_out_, ph, px, true);
  AddBiasRows(px, R, d, bias_of(*ffn_out_).data_ptr<float>());
  return x;
}

DenoiserImpl::DenoiserImpl(const DenoiserConfig& config, int64_t context_dim) : config_(config) {
  const int64_t d = config.d;
  input_ = register_module("input", torch::nn::Linear(2, d));
  own_context_ = register_module("own_context", torch::nn::Linear(context_dim, d));
  step_embedding_ = register_module("step_embedding", torch::nn::Embedding(kPredSteps, d));
  role_embedding_ = register_module("role_embedding", torch::nn::Embedding(kNumRoles, d));
  level_mlp_ = register_module("level_mlp",
                               torch::nn::Sequential(torch::nn::Linear(config.level_embed, d),
                                                     torch::nn::GELU(), torch::nn::Linear(d, d)));
  for (int l = 0; l < config.layers; ++l) {
    layers_.push_back(
        register_module("layer" + std::to_string(l), DenoiserLayer(config, context_dim)));
  }
  final_norm_ = register_module("final_norm", Norm(d));
  output_ = register_module("output", torch::nn::Linear(d, 2));
}

DenoiserContext DenoiserImpl::Prepare(const EncodedScene& encoded, const torch::Tensor& agent_role,
                                      const torch::Tensor& agent_mask) {
  const int64_t N = encoded.tokens.size(0), M = encoded.tokens.size(1), A = agent_role.size(1);
  DenoiserContext c;
  for (DenoiserLayer& layer : layers_) {
    auto [k, v] = layer->ContextKeysValues(encoded.tokens);
    c.keys.push_back(k);
    c.values.push_back(v);
  }
  // Without padding (a single planning scene) the biases are all zero and are left out.
  if (!encoded.mask.all().item<bool>()) {
    c.context_bias = MaskBias(encoded.mask).view({N, 1, M, 1});
  }
  c.own_tokens = ApplyLinear(*own_context_, encoded.tokens.narrow(1, 0, A));
  c.agent_role = agent_role;
  if (!agent_mask.all().item<bool>()) c.agent_bias = MaskBias(agent_mask).view({N, 1, 1, A, 1});
  return c;
}

torch::Tensor DenoiserImpl::LevelFeatures(const torch::Tensor& level) const {
  const int64_t half = config_.level_embed / 2;
  const auto options = torch::TensorOptions().dtype(torch::kFloat32).device(level.device());
  const torch::Tensor freqs =
      torch::exp(torch::arange(half, options) * (-std::log(10000.0) / static_cast<double>(half)));
  const torch::Tensor args = level.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
  return torch::cat({torch::sin(args), torch::cos(args)}, 1);
}

torch::Tensor DenoiserImpl::forward(const torch::Tensor& x, const torch::Tensor& level,
                                    const DenoiserContext& context) {
  ++forward_calls_;
  const int64_t N = x.size(0), T = x.size(2), d = config_.d;
  const torch::Tensor steps =
      torch::arange(T, torch::TensorOptions().dtype(torch::kInt64).device(x.device()));
  torch::Tensor h = ApplyLinear(*input_, x) + step_embedding_(steps).view({1, 1, T, d}) +
                    (role_embedding_(context.agent_role) + context.own_tokens).unsqueeze(2) +
                    level_mlp_->forward(LevelFeatures(level)).view({N, 1, 1, d});
  for (size_t l = 0; l < layers_.size(); ++l) {
    h = layers_[l]->forward(h, context.keys[l], context.values[l], context);
  }
  return ApplyLinear(*output_, final_norm_(h));
}

}  // namespace sage
