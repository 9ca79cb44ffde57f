#include "sage_core/model/sage_model.h"

#include "sage_core/model/model_error.h"

namespace sage {

SageModelImpl::SageModelImpl(const ModelConfig& config)
    : config_(config), schedule_(config.diffusion) {
  ValidateModelConfig(config, "model config");
  encoder_ = register_module("encoder", SceneEncoder(config.encoder));
  denoiser_ = register_module("denoiser", Denoiser(config.denoiser, config.encoder.d));
}

DenoiserContext SageModelImpl::EncodeContext(const SceneBatch& batch) {
  const EncodedScene encoded = encoder_->forward(batch);
  return denoiser_->Prepare(encoded, batch.agent_role, batch.agent_mask);
}

torch::Tensor SageModelImpl::DiffusionLoss(const SceneBatch& batch, torch::Generator& generator,
                                           double robot_weight) {
  if (!batch.has_target) throw ModelError("diffusion loss: the batch has no target");
  // Drawn on the CPU (the generator's device), then moved next to the batch.
  const auto cpu = torch::TensorOptions().dtype(torch::kFloat32);
  const torch::Tensor level = torch::randint(1, schedule_.steps() + 1, {batch.num_scenes},
                                             generator, cpu.dtype(torch::kInt64));
  const torch::Tensor noise = torch::randn(batch.target.sizes(), generator, cpu);
  const torch::Device device = batch.target.device();
  return DiffusionLoss(batch, level.to(device), noise.to(device), robot_weight);
}

torch::Tensor SageModelImpl::DiffusionLoss(const SceneBatch& batch, const torch::Tensor& level,
                                           const torch::Tensor& noise, double robot_weight) {
  if (!batch.has_target) throw ModelError("diffusion loss: the batch has no target");
  const int64_t B = batch.num_scenes;
  const torch::Tensor abar =
      schedule_.alpha_bar_tensor().to(level.device()).index_select(0, level).view({B, 1, 1, 1});
  const torch::Tensor noisy = abar.sqrt() * batch.target + (1.0 - abar).sqrt() * noise;
  const DenoiserContext context = EncodeContext(batch);
  const torch::Tensor predicted = denoiser_->forward(noisy, level, context);
  torch::Tensor mask = batch.target_mask.unsqueeze(-1).to(torch::kFloat32);
  if (robot_weight != 1.0 && batch.max_robots > 0) {
    // The executed plan is the robots' rows; with 1-4 robots among up to 16 entities the plain
    // mean spends most of the model on entity forecasts.
    torch::Tensor weight = torch::ones({1, batch.num_agents(), 1, 1}, mask.options());
    weight.slice(1, 0, batch.max_robots).fill_(robot_weight);
    mask = mask * weight;
  }
  return ((predicted - noise).square() * mask).sum() / (2.0 * mask.sum()).clamp_min(1.0);
}

int64_t ParameterCountLowerBound(const ModelConfig& config) {
  const EncoderConfig& e = config.encoder;
  const DenoiserConfig& n = config.denoiser;
  const int64_t slots = RelationTable::Make(e.homogeneous, e.r2r_edges).num_slots;
  const int64_t motion = e.lstm_hidden, embed = e.embed_dim, goal = e.goal_dim, d = e.d;
  const int64_t fused = motion + 3 * embed + goal;
  int64_t count = 4 * motion * (kHistoryFeatures + motion)  // LSTM input and recurrent weights
                  + 4 * motion + motion * motion            // state MLP
                  + 2 * embed + embed * embed + 2 * goal + goal * goal + fused * d + d * d;
  count += e.layers * ((3 * slots + 1 + 2 * e.ffn_mult) * d * d);  // W_q,k,v per slot, W_o, FFN
  count += d * d;                                                  // context projection
  const int64_t m = n.d;
  count += 2 * m + d * m + n.level_embed * m + m * m + 2 * m;  // input, own context, level, output
  // Per layer: time and agent attention (qkv, out), cross attention (q, kv, out), FFN.
  count += n.layers * ((3 + 1 + 3 + 1 + 1 + 1 + 2 * n.ffn_mult) * m * m + 2 * d * m);
  return count;
}

int64_t SageModelImpl::ParameterCount() const {
  int64_t n = 0;
  for (const auto& p : parameters()) n += p.numel();
  return n;
}

}  // namespace sage
