// The strided reverse DDPM sampler of SPEC section 5, unguided or with the robot-only guided
// correction of section 6 at every step, optionally two-stage; N_samp samples of every scene
// in one batched denoiser call per step, the encoder and the context keys/values computed once.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "sage_core/guidance/guidance.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/model/sage_model.h"
#include "sage_core/model/scene_batch.h"

namespace sage {

// How S_k' follows from the step's (guided) clean estimate S~. kSpec (SPEC section 5):
// sqrt(abar_k') S~ + sqrt(1 - abar_k') z with fresh noise z. kDdim (Song et al.'s DDIM, eta = 0):
// the same with z replaced by the noise implied by S_k and S~, eps~ = (S_k - sqrt(abar_k) S~) /
// sqrt(1 - abar_k), so that only the initial noise is random and fewer, larger steps keep the
// sample's course.
enum class ReverseUpdate { kSpec, kDdim };
std::string ToString(ReverseUpdate update);  // "spec" or "ddim"
// Empty when `text` names an update, else "unknown sampler '<text>' (known: spec, ddim)".
std::string ReverseUpdateProblem(const std::string& text);
// Parses "spec" or "ddim"; other text throws ModelError("<what>: <problem>").
ReverseUpdate ParseReverseUpdate(const std::string& text, const std::string& what);

struct SamplerOptions {
  int num_samples = 20;  // N_samp
  int stride = 10;       // s
  bool guided = true;
  GuidanceConfig guidance;  // used when guided (guidance.enabled is ignored)
  // Two-stage variant: stage 1 samples the joint sequence unguided and keeps its entity part
  // E*; stage 2 samples again with the entity components pinned to E*: the initial entity
  // noise is sqrt(abar_K) E* + sqrt(1 - abar_K) z, every clean estimate's entity part is
  // replaced by E* before guidance and re-noising, so the denoiser sees the frozen entities at
  // the current noise level and the output's entities are E* exactly. Twice the denoiser calls.
  bool two_stage = false;
  bool compute_energy = true;  // J of every final sample (needs the batch's energy context)
  // The denoiser's projections; bf16 runs in float32 where the CPU lacks bf16 dot products.
  GemmPrecision precision = GemmPrecision::kFloat32;
  ReverseUpdate update = ReverseUpdate::kSpec;
};

struct SampleOutput {
  torch::Tensor samples;  // [S, B, A, 12, 2] normalised velocities (times velocity_scale: m/s)
  torch::Tensor energy;   // [S, B] J of each final sample (when computed)
  int denoiser_calls = 0;
  GemmPrecision precision = GemmPrecision::kFloat32;  // the one used
  double encoder_ms = 0.0;
  double denoiser_ms = 0.0;  // denoiser forwards and the reverse-step arithmetic
  double guidance_ms = 0.0;  // guided corrections and the final energies
};

// The reverse levels k = K, K - s, ... while k > 0: ceil(K / s) of them.
std::vector<int> ReverseLevels(int steps, int stride);

// Deterministic given `seed` (one CPU generator draws all noise). Runs without autograd except
// inside the guided correction.
SampleOutput SampleScenes(SageModel& model, const SceneBatch& batch, const SamplerOptions& options,
                          uint64_t seed);

}  // namespace sage
