#include "experiments/lib/table_cell.h"

#include <chrono>
#include <cmath>

#include "common/split_mix64.h"
#include "experiments/lib/table_spec.h"
#include "sage_core/data/dataset_cache.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/metrics/open_loop.h"
#include "sage_core/planners/constant_velocity.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/planners/social_force_planner.h"
#include "sage_core/sim/episode_generator.h"
#include "sage_core/sim/scenario_windows.h"

namespace sage {
namespace {

using nlohmann::json;

std::string DatasetKey(const json& data) {
  return data["dataset"].get<std::string>() + "|" + data["pseudo_roles"].get<std::string>() + "|" +
         std::to_string(data["num_robots"].get<int>());
}

// The generated test episodes of the subset, one window per episode (20 recorded steps).
std::vector<SceneWindow> SimWindows(const json& data, const std::vector<int64_t>& episodes) {
  EpisodeGeneratorConfig config;
  config.set = *ParseEpisodeSet(data["episode_set"].get<std::string>());
  config.split = *ParseEpisodeSplit(data["episode_split"].get<std::string>());
  config.seed = data["episode_seed"];
  config.min_robots = config.max_robots = data["robots"];
  config.entities = data["entities"];
  ValidateEpisodeGeneratorConfig(config);
  const EpisodeGenerator generator(config);
  ScenarioWindowOptions options;
  options.max_entities = data["max_entities"];
  // One window per episode: its first t0 (the episodes record exactly 20 steps).
  options.stride = 1;
  std::vector<SceneWindow> windows;
  for (const int64_t index : episodes) {
    std::vector<SceneWindow> w = ScenarioWindows(generator.Generate(index), options);
    if (w.empty()) {
      throw TableError("sim episode " + std::to_string(index) + " of " +
                       data["episode_set"].get<std::string>() + " yields no window");
    }
    windows.push_back(std::move(w.front()));
  }
  return windows;
}

}  // namespace

std::vector<int64_t> EveryKthSubset(int64_t n, int subset) {
  std::vector<int64_t> out;
  if (n <= 0) return out;
  const int64_t k = (subset <= 0 || subset >= n) ? 1 : (n + subset - 1) / subset;
  for (int64_t i = 0; i < n; i += k) out.push_back(i);
  return out;
}

uint64_t WindowPlanSeed(uint64_t seed, int64_t index) {
  return SplitMix64(SplitMix64(seed) ^ static_cast<uint64_t>(index));
}

TableCellRunner::TableCellRunner(TableCellRunnerOptions options) : options_(std::move(options)) {}

const std::vector<SceneWindow>& TableCellRunner::DatasetWindows(const json& data) {
  const std::string key = DatasetKey(data);
  if (const auto it = datasets_.find(key); it != datasets_.end()) return it->second;
  const DatasetSpec spec = TablePartDataset(data);
  ValidateSpec(spec);
  CacheOptions cache;
  cache.cache_dir = options_.cache_dir;
  cache.warnings = options_.log;
  LoadedDataset loaded = LoadOrBuildDataset(spec, options_.data_root, cache);
  if (options_.log) {
    *options_.log << "tables: " << key << ": " << loaded.windows.size() << " windows"
                  << (loaded.from_cache ? " (cache)" : " (built)") << "\n";
  }
  return datasets_.emplace(key, std::move(loaded.windows)).first->second;
}

std::unique_ptr<Planner> TableCellRunner::MakeCellPlanner(const json& planner) const {
  const std::string name = planner["name"];
  if (name == "constant_velocity") return std::make_unique<ConstantVelocityPlanner>();
  if (name == "constant_velocity_goal") {
    ConstantVelocityOptions o;
    o.mode = ConstantVelocityOptions::Mode::kTowardGoal;
    return std::make_unique<ConstantVelocityPlanner>(o);
  }
  if (name == "social_force") return std::make_unique<SocialForcePlanner>();
  json options = planner;
  options.erase("name");
  options.erase("checkpoint_key");
  options.erase("checkpoint_sha256");
  return std::make_unique<SagePlanner>(SagePlannerConfigFromJson(options, "planner"));
}

json TableCellRunner::Run(const json& cell) {
  const json& data = cell.at("data");
  const int subset = cell.at("subset");
  const uint64_t seed = cell.at("seed");
  std::vector<SceneWindow> sim_windows;
  const std::vector<SceneWindow>* windows = nullptr;
  std::vector<int64_t> chosen;
  int64_t total = 0;
  if (data.at("source") == "sim") {
    total = data.at("episodes");
    const std::vector<int64_t> episodes = EveryKthSubset(total, subset);
    sim_windows = SimWindows(data, episodes);
    windows = &sim_windows;
    for (size_t i = 0; i < sim_windows.size(); ++i) chosen.push_back(static_cast<int64_t>(i));
  } else {
    windows = &DatasetWindows(data);
    total = static_cast<int64_t>(windows->size());
    chosen = EveryKthSubset(total, subset);
  }
  if (chosen.empty()) throw TableError("cell data " + data.dump() + ": no windows");

  const std::unique_ptr<Planner> planner = MakeCellPlanner(cell.at("planner"));
  const SafetyProfile profile = (*windows)[chosen.front()].observation.profile;
  OpenLoopAccumulator accumulator(MetricSettings::ForProfile(profile));
  double plan_ms = 0.0;
  for (const int64_t index : chosen) {
    const SceneWindow& window = (*windows)[index];
    const auto start = std::chrono::steady_clock::now();
    const PlanSet plan = planner->Plan(window.observation, WindowPlanSeed(seed, index));
    plan_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    accumulator.Add(window, plan.robot_samples, plan.entity_samples);
  }
  json metrics = json::object();
  for (const auto& [name, value] : accumulator.ToMap()) {
    metrics[name] = std::isfinite(value) ? json(value) : json(nullptr);
  }
  metrics["Runtime"] = plan_ms / static_cast<double>(chosen.size());
  const int64_t k = chosen.size() > 1 ? chosen[1] - chosen[0] : 1;
  return {{"metrics", metrics},
          {"windows", chosen.size()},
          {"windows_total", total},
          {"subset_rule",
           data.at("source") == "sim"
               ? "episodes 0, " + std::to_string(k) + ", ... of " + std::to_string(total)
               : "every " + std::to_string(k) + "-th window of " + std::to_string(total)},
          {"planner", planner->Name()}};
}

}  // namespace sage
