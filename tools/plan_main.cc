// sage_plan: one SAGE plan for a scene file (an Observation in JSON, sage_core/model/
// PLAN_FORMAT.md): the samples, the chosen plan and the timing as JSON.
// Usage: sage_plan --checkpoint model.ckpt --scene scene.json [--out plan.json] [--seed 1]
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>

#include "common/atomic_file.h"
#include "common/command_line.h"
#include "common/json_reader.h"
#include "sage_core/model/plan_io.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/runtime.h"

int main(int argc, char** argv) {
  CLI::App app{"Plan with SAGE for one scene file."};
  std::string checkpoint, scene, out, planner_config;
  uint64_t seed = 1;
  int threads = 0, samples = 0, stride = 0;
  double lambda = 0.0;
  bool unguided = false, two_stage = false, also_unguided = false;
  app.add_option("--checkpoint", checkpoint, "SAGE checkpoint")->required();
  app.add_option("--scene", scene, "scene JSON (PLAN_FORMAT.md)")->required();
  app.add_option("--out", out, "plan JSON (default: standard output)");
  app.add_option("--planner-config", planner_config, "SagePlannerConfig JSON (switches, weights)");
  app.add_option("--seed", seed, "sampling seed")->check(sage::Seed());
  app.add_option("--threads", threads, "CPU threads (0: all cores)")->check(sage::ThreadCount());
  // Given values always reach the planner, which rejects those out of range (0 samples used to
  // mean "the default" silently).
  CLI::Option* samples_option = app.add_option("--samples", samples, "N_samp (default 20)");
  CLI::Option* stride_option = app.add_option("--stride", stride, "sampling stride s (default 10)");
  CLI::Option* lambda_option =
      app.add_option("--lambda", lambda, "guidance strength")->check(sage::NonNegativeFinite());
  std::string precision;
  app.add_option("--precision", precision, "denoiser projections: float32 (default) or bf16")
      ->check(CLI::IsMember({"float32", "bf16"}));
  std::string sampler;
  app.add_option("--sampler", sampler, "reverse update: spec (default) or ddim")
      ->check(CLI::IsMember({"spec", "ddim"}));
  app.add_flag("--unguided", unguided, "no guidance");
  app.add_flag("--two-stage", two_stage, "entities first and frozen, then robots");
  app.add_flag("--also-unguided", also_unguided, "also report the unguided samples");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;
  try {
    sage::ConfigureRuntime(threads);
    sage::SagePlannerConfig config;
    if (!planner_config.empty()) {
      config = sage::SagePlannerConfigFromJson(sage::ReadJsonFile(planner_config), planner_config);
    }
    config.checkpoint = checkpoint;
    if (*samples_option) config.num_samples = samples;
    if (*stride_option) config.stride = stride;
    if (*lambda_option) config.guidance.lambda = lambda;
    if (!precision.empty()) config.precision = sage::ParseGemmPrecision(precision, "--precision");
    if (!sampler.empty()) config.sampler = sage::ParseReverseUpdate(sampler, "--sampler");
    if (unguided) config.guided = false;
    if (two_stage) config.two_stage = true;
    if (also_unguided) config.compute_unguided = true;
    const sage::Observation observation = sage::ReadObservationFile(scene);
    sage::SagePlanner planner(config);
    const sage::PlanSet plan = planner.Plan(observation, seed);
    nlohmann::json j = sage::PlanToJson(plan, observation);
    j["planner"] = planner.Name();
    j["checkpoint"] = checkpoint;
    j["scene"] = scene;
    j["seed"] = seed;
    const std::string text = j.dump(1) + "\n";
    if (out.empty()) {
      std::cout << text;
    } else {
      sage::WriteFileAtomically(out, text);
    }
    std::cerr << "sage_plan: " << plan.choice << ", " << plan.timing.total_ms << " ms\n";
    return 0;
  } catch (const std::exception& e) {
    std::string message = e.what();
    std::cerr << "sage_plan: " << message.substr(0, message.find('\n')) << "\n";
    return 2;
  }
}
