// sage_plan_bench: SAGE planning latency per plan (20 samples, stride 10) for (N_r, N_e) =
// (1, 8), (3, 50), (20, 50), guided and unguided, split into encoder, denoiser and guidance
// time; batched evaluation throughput; and the training step throughput at batch 128 for
// ETH/UCY-sized (1 + 8) and simulation-sized (3 + 20) scenes.
// Environment: SAGE_THREADS (default: all cores), SAGE_BENCH_CHECKPOINT (default: the default
// model config with random weights; the cost does not depend on the weights).
#include <ATen/CPUGeneratorImpl.h>
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "sage_core/model/checkpoint.h"
#include "sage_core/model/sampler.h"
#include "sage_core/model/synthetic_windows.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/runtime.h"

namespace sage {
namespace {

SageModel BenchModel() {
  const char* path = std::getenv("SAGE_BENCH_CHECKPOINT");
  if (path != nullptr && *path != '\0') return LoadCheckpoint(path).model;
  torch::manual_seed(1);
  return SageModel(ModelConfig{});
}

SageModel& SharedModel() {
  static SageModel model = BenchModel();
  return model;
}

void BM_Plan(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0)), entities = static_cast<int>(state.range(1));
  SagePlannerConfig config;
  config.guided = state.range(2) != 0;
  config.precision = state.range(3) != 0 ? GemmPrecision::kBfloat16 : GemmPrecision::kFloat32;
  config.guidance.autograd = state.range(4) != 0;  // the guidance gradient through autograd
  SagePlanner planner(config, SharedModel());
  const Observation o = MakeSyntheticObservation(robots, entities, 11);
  PlanTiming sum;
  uint64_t seed = 0;
  for (auto _ : state) {
    const PlanSet plan = planner.Plan(o, ++seed);
    benchmark::DoNotOptimize(plan.chosen_sample);
    sum.encoder_ms += plan.timing.encoder_ms;
    sum.denoiser_ms += plan.timing.denoiser_ms;
    sum.guidance_ms += plan.timing.guidance_ms;
    sum.total_ms += plan.timing.total_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["encoder_ms"] = sum.encoder_ms / n;
  state.counters["denoiser_ms"] = sum.denoiser_ms / n;
  state.counters["guidance_ms"] = sum.guidance_ms / n;
  state.counters["plan_ms"] = sum.total_ms / n;
  state.SetLabel(std::string(config.guided ? "guided" : "unguided") +
                 (config.guided && config.guidance.autograd ? " autograd" : "") + " " +
                 ToString(EffectiveGemmPrecision(config.precision)) +
                 " N_r=" + std::to_string(robots) + " N_e=" + std::to_string(entities));
}
BENCHMARK(BM_Plan)
    ->ArgNames({"robots", "entities", "guided", "bf16", "autograd"})
    ->ArgsProduct({{1}, {8}, {1, 0}, {0, 1}, {0}})
    ->ArgsProduct({{3, 20}, {50}, {1, 0}, {0, 1}, {0}})
    // The guided float32 plans again with the guidance gradient through autograd (before
    // energy_gradient.h).
    ->Args({1, 8, 1, 0, 1})
    ->Args({3, 50, 1, 0, 1})
    ->Args({20, 50, 1, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// Open-loop evaluation: guided sampling of a batch of ETH/UCY-sized windows in one call.
void BM_BatchedEvaluation(benchmark::State& state) {
  SyntheticOptions options;
  options.num_windows = static_cast<int>(state.range(0));
  options.robots = 1;
  options.entities = 8;
  const std::vector<SceneWindow> windows = MakeSyntheticWindows(options);
  std::vector<const SceneWindow*> pointers;
  for (const auto& w : windows) pointers.push_back(&w);
  SceneBatchOptions batch_options;
  batch_options.with_energy = true;
  const SceneBatch batch = BuildSceneBatch(pointers, SharedModel()->config(), batch_options);
  SamplerOptions sampler;
  uint64_t seed = 0;
  for (auto _ : state) {
    const SampleOutput out = SampleScenes(SharedModel(), batch, sampler, ++seed);
    benchmark::DoNotOptimize(out.samples.data_ptr());
  }
  state.counters["windows_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * options.num_windows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchedEvaluation)->Arg(16)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One AdamW step at batch 128 (forward, backward, update) on scenes of the given size.
void BM_TrainStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0)), entities = static_cast<int>(state.range(1));
  SyntheticOptions options;
  options.num_windows = 128;
  options.robots = robots;
  options.entities = entities;
  const std::vector<SceneWindow> windows = MakeSyntheticWindows(options);
  std::vector<const SceneWindow*> pointers;
  for (const auto& w : windows) pointers.push_back(&w);
  torch::manual_seed(2);
  SageModel model(ModelConfig{});
  model->train();
  torch::optim::AdamW optimizer(model->parameters(),
                                torch::optim::AdamWOptions(3e-4).weight_decay(1e-4));
  int64_t step = 0;
  for (auto _ : state) {
    // Batch assembly is part of the step, as in sage_train.
    const SceneBatch batch = BuildSceneBatch(pointers, model->config());
    torch::Generator generator = at::detail::createCPUGenerator(++step);
    const torch::Tensor loss = model->DiffusionLoss(batch, generator);
    optimizer.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(model->parameters(), 1.0);
    optimizer.step();
    benchmark::DoNotOptimize(loss.item<float>());
  }
  state.counters["windows_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * 128), benchmark::Counter::kIsRate);
  state.SetLabel("N_r=" + std::to_string(robots) + " N_e=" + std::to_string(entities));
}
BENCHMARK(BM_TrainStep)
    ->ArgNames({"robots", "entities"})
    ->Args({1, 8})
    ->Args({3, 20})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

}  // namespace
}  // namespace sage

int main(int argc, char** argv) {
  const char* threads = std::getenv("SAGE_THREADS");
  const sage::RuntimeReport runtime = sage::ConfigureRuntime(threads ? std::atoi(threads) : 0);
  std::cerr << "sage_plan_bench: " << runtime.summary() << ", parameters "
            << sage::SharedModel()->ParameterCount() << "\n";
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
