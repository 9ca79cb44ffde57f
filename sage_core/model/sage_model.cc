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

int64_t SageModelImpl::ParameterCount() const {
  int64_t n = 0;
  for (const auto& p : parameters()) n += p.numel();
  return n;
}

}  // namespace sage
