// The SAGE network: the HGT scene encoder (Phase 1) and the joint denoiser (Phase 2) with the
// DDPM schedule they were trained for, and the masked noise-prediction training loss.
#pragma once

#include <torch/torch.h>

#include "sage_core/model/denoiser.h"
#include "sage_core/model/model_config.h"
#include "sage_core/model/noise_schedule.h"
#include "sage_core/model/scene_batch.h"
#include "sage_core/model/scene_encoder.h"

namespace sage {

class SageModelImpl : public torch::nn::Module {
 public:
  explicit SageModelImpl(const ModelConfig& config);

  // L_diff = masked mean over valid (agent, step, coordinate) entries of (eps - eps_theta)^2,
  // with k uniform in 1..K and eps ~ N(0, I), both drawn from `generator`. robot_weight > 1
  // makes it a weighted mean in which every robot entry counts robot_weight times an entity's
  // (1: the paper's plain mean, bit for bit).
  torch::Tensor DiffusionLoss(const SceneBatch& batch, torch::Generator& generator,
                              double robot_weight = 1.0);
  // The same loss with given levels [B] and noise [B, A, 12, 2] (deterministic evaluation).
  torch::Tensor DiffusionLoss(const SceneBatch& batch, const torch::Tensor& level,
                              const torch::Tensor& noise, double robot_weight = 1.0);

  // Encoder once, then the denoiser context (cross-attention keys/values) for the batch.
  DenoiserContext EncodeContext(const SceneBatch& batch);

  const ModelConfig& config() const { return config_; }
  const NoiseSchedule& schedule() const { return schedule_; }
  SceneEncoder& encoder() { return encoder_; }
  Denoiser& denoiser() { return denoiser_; }
  int64_t ParameterCount() const;

 private:
  ModelConfig config_;
  NoiseSchedule schedule_;
  SceneEncoder encoder_{nullptr};
  Denoiser denoiser_{nullptr};
};
TORCH_MODULE(SageModel);

// The parameters in the weight matrices of SageModel(config) (biases, norms, embeddings and
// gates left out: within a few percent below ParameterCount()), from the config alone. A reader
// compares it with what a file claims before building, so that a header naming an enormous
// model is refused instead of allocated.
int64_t ParameterCountLowerBound(const ModelConfig& config);

}  // namespace sage
