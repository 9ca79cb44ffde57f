// Phase 2 noise predictor eps_theta(S_k, k, C_ctx) (SPEC section 5): per-step agent tokens with
// a diffusion-level embedding, step, role and own-context embeddings, then pre-LN layers of
// temporal self-attention (an agent's 12 steps), agent-wise attention (all agents at one step),
// cross-attention to the context tokens and a GELU FFN.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "sage_core/model/bf16_projection.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/model/model_config.h"
#include "sage_core/model/scene_encoder.h"

namespace sage {

// What the denoiser needs from the encoder, computed once per plan (or training batch) and
// reused at every reverse step: cross-attention keys and values per layer, the key bias of the
// context tokens, the agents' own context tokens projected, and the agent key bias. The biases
// are undefined where nothing is padded.
struct DenoiserContext {
  std::vector<torch::Tensor> keys, values;  // per layer [N, H, M, d_h]
  torch::Tensor context_bias;               // [N, 1, M, 1] key-padding bias over C_ctx
  torch::Tensor own_tokens;                 // [N, A, d]
  torch::Tensor agent_role;                 // [N, A] int64
  torch::Tensor agent_bias;                 // [N, 1, 1, A, 1] key-padding bias over agents
  // Of the fused inference path's projections (the autograd path is always float32).
  GemmPrecision precision = GemmPrecision::kFloat32;

  int64_t rows() const { return own_tokens.size(0); }
  // Every row repeated `times` times, sample-major (row s * N + n).
  DenoiserContext Repeat(int64_t times) const;
};

class DenoiserLayerImpl : public torch::nn::Module {
 public:
  DenoiserLayerImpl(const DenoiserConfig& config, int64_t context_dim);
  // x: [N, A, T, d]. Without gradients (sampling), float32 on the CPU, the layer runs as fused
  // kernels (token_kernels.h, oneDNN's GEMM into per-call buffers), equal to the autograd path
  // up to float rounding (bf16 projections when context.precision says so); training and CUDA
  // take the LibTorch path.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& context_keys,
                        const torch::Tensor& context_values, const DenoiserContext& context);
  // Cross-attention keys and values of the context tokens [N, M, context_dim].
  std::pair<torch::Tensor, torch::Tensor> ContextKeysValues(const torch::Tensor& tokens);

 private:
  // The inference path of forward.
  torch::Tensor ForwardFused(const torch::Tensor& x, const torch::Tensor& context_keys,
                             const torch::Tensor& context_values, const DenoiserContext& context);

  int64_t d_, heads_, head_dim_;
  torch::nn::LayerNorm norm_time_{nullptr}, norm_agent_{nullptr}, norm_cross_{nullptr},
      norm_ffn_{nullptr};
  torch::nn::Linear qkv_time_{nullptr}, out_time_{nullptr}, qkv_agent_{nullptr},
      out_agent_{nullptr}, q_cross_{nullptr}, kv_cross_{nullptr}, out_cross_{nullptr};
  torch::nn::Sequential ffn_{nullptr};
  // ffn_'s two linear layers (registered through ffn_ only), evaluated one by one.
  torch::nn::Linear ffn_in_{nullptr}, ffn_out_{nullptr};
  Bf16Projections bf16_;  // the projections' bf16 weights and primitives, made on first use
};
TORCH_MODULE(DenoiserLayer);

class DenoiserImpl : public torch::nn::Module {
 public:
  DenoiserImpl(const DenoiserConfig& config, int64_t context_dim);

  // Context of scenes with A = agent_role.size(1) agents (robots then entities, as in C_ctx).
  DenoiserContext Prepare(const EncodedScene& encoded, const torch::Tensor& agent_role,
                          const torch::Tensor& agent_mask);
  // x: noisy S_k [N, A, 12, 2]; level: k per row [N] int64. Returns predicted noise.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& level,
                        const DenoiserContext& context);

  // Forward passes since construction (the sampler's cost is counted in these).
  int64_t forward_calls() const { return forward_calls_; }

 private:
  torch::Tensor LevelFeatures(const torch::Tensor& level) const;

  DenoiserConfig config_;
  torch::nn::Linear input_{nullptr}, own_context_{nullptr}, output_{nullptr};
  torch::nn::Embedding step_embedding_{nullptr}, role_embedding_{nullptr};
  torch::nn::Sequential level_mlp_{nullptr};
  std::vector<DenoiserLayer> layers_;
  torch::nn::LayerNorm final_norm_{nullptr};
  int64_t forward_calls_ = 0;
};
TORCH_MODULE(Denoiser);

}  // namespace sage
