#include "sage_core/model/sampler.h"

#include <ATen/CPUGeneratorImpl.h>

#include <chrono>
#include <cmath>

#include "sage_core/model/model_error.h"

namespace sage {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

}  // namespace

std::string ToString(ReverseUpdate update) {
  return update == ReverseUpdate::kDdim ? "ddim" : "spec";
}

std::string ReverseUpdateProblem(const std::string& text) {
  if (text == "spec" || text == "ddim") return "";
  return "unknown sampler '" + text + "' (known: spec, ddim)";
}

ReverseUpdate ParseReverseUpdate(const std::string& text, const std::string& what) {
  if (const std::string problem = ReverseUpdateProblem(text); !problem.empty()) {
    throw ModelError(what + ": " + problem);
  }
  return text == "ddim" ? ReverseUpdate::kDdim : ReverseUpdate::kSpec;
}

std::vector<int> ReverseLevels(int steps, int stride) {
  std::vector<int> levels;
  for (int k = steps; k > 0; k -= stride) levels.push_back(k);
  return levels;
}

SampleOutput SampleScenes(SageModel& model, const SceneBatch& batch, const SamplerOptions& options,
                          uint64_t seed) {
  if (options.num_samples < 1) throw ModelError("sampler: num_samples must be >= 1");
  if (options.stride < 1) throw ModelError("sampler: stride must be >= 1");
  if ((options.guided || options.compute_energy) && !batch.has_energy) {
    throw ModelError("sampler: guidance and energies need the batch's energy context");
  }
  torch::NoGradGuard no_grad;
  model->eval();
  const NoiseSchedule& schedule = model->schedule();
  const double velocity_scale = model->config().norm.velocity_scale;
  const double clip = model->config().norm.sample_clip;
  const int64_t S = options.num_samples, B = batch.num_scenes, R = batch.max_robots,
                A = batch.num_agents(), T = kPredSteps;
  const int64_t N = S * B;
  const torch::Device device = batch.robot_state.device();
  const auto float_options = torch::TensorOptions().dtype(torch::kFloat32).device(device);
  torch::Generator generator = at::detail::createCPUGenerator(seed);

  SampleOutput out;
  Clock::time_point start = Clock::now();
  DenoiserContext context = model->EncodeContext(batch).Repeat(S);
  context.precision = out.precision = EffectiveGemmPrecision(options.precision);
  out.encoder_ms = Ms(start);
  EnergyContext energy_rows;
  if (batch.has_energy) energy_rows = RepeatRows(batch.energy, S);
  GuidanceConfig guidance = options.guidance;
  guidance.enabled = true;
  const std::vector<int> levels = ReverseLevels(schedule.steps(), options.stride);

  // One reverse pass; `frozen_entities` ([N, E, T, 2]) pins the entity part (stage 2).
  auto reverse = [&](bool guided, const torch::Tensor& frozen_entities) {
    auto noise = [&]() {
      return torch::randn({N, A, T, 2}, generator, torch::TensorOptions().dtype(torch::kFloat32))
          .to(device);
    };
    torch::Tensor x = noise();
    const bool pinned = frozen_entities.defined();
    if (pinned) {
      const double ab = schedule.alpha_bar(levels.front());
      x.narrow(1, R, A - R)
          .copy_(std::sqrt(ab) * frozen_entities + std::sqrt(1.0 - ab) * x.narrow(1, R, A - R));
    }
    for (int k : levels) {
      Clock::time_point t0 = Clock::now();
      const torch::Tensor level = torch::full({N}, k, float_options.dtype(torch::kInt64));
      const torch::Tensor eps = model->denoiser()->forward(x, level, context);
      ++out.denoiser_calls;
      const double ab = schedule.alpha_bar(k);
      torch::Tensor s_hat = ((x - std::sqrt(1.0 - ab) * eps) / std::sqrt(ab)).clamp(-clip, clip);
      if (pinned) s_hat.narrow(1, R, A - R).copy_(frozen_entities);
      out.denoiser_ms += Ms(t0);
      if (guided) {
        Clock::time_point g0 = Clock::now();
        s_hat = GuidedCorrection(s_hat, velocity_scale, energy_rows, guidance).corrected;
        out.guidance_ms += Ms(g0);
      }
      Clock::time_point t1 = Clock::now();
      const int next = std::max(k - options.stride, 0);
      if (next > 0) {
        const double ab_next = schedule.alpha_bar(next);
        const torch::Tensor z = options.update == ReverseUpdate::kDdim
                                    ? (x - std::sqrt(ab) * s_hat) / std::sqrt(1.0 - ab)
                                    : noise();
        x = std::sqrt(ab_next) * s_hat + std::sqrt(1.0 - ab_next) * z;
      } else {
        x = s_hat;
      }
      out.denoiser_ms += Ms(t1);
    }
    return x;
  };

  torch::Tensor result;
  if (options.two_stage) {
    const torch::Tensor stage1 = reverse(false, torch::Tensor());
    result = reverse(options.guided, stage1.narrow(1, R, A - R).contiguous());
  } else {
    result = reverse(options.guided, torch::Tensor());
  }
  out.samples = result.view({S, B, A, T, 2});
  if (options.compute_energy) {
    Clock::time_point g0 = Clock::now();
    const EnergyTerms terms =
        ComputeEnergy(energy_rows, result.narrow(1, 0, R) * velocity_scale,
                      result.narrow(1, R, A - R) * velocity_scale, options.guidance.weights);
    out.energy = terms.total.view({S, B});
    out.guidance_ms += Ms(g0);
  }
  return out;
}

}  // namespace sage
