// Shared helpers of the model tests: a small model config that keeps every test fast.
#pragma once

#include "sage_core/model/model_config.h"

namespace sage::testing {

inline ModelConfig SmallConfig() {
  ModelConfig c;
  c.encoder.d = 32;
  c.encoder.heads = 4;
  c.encoder.lstm_hidden = 16;
  c.encoder.embed_dim = 8;
  c.encoder.goal_dim = 8;
  c.denoiser.d = 32;
  c.denoiser.heads = 4;
  c.denoiser.layers = 2;
  c.denoiser.level_embed = 16;
  return c;
}

}  // namespace sage::testing
