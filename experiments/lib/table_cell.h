// Evaluates one table cell open loop: the part's windows (a recorded dataset split or generated
// simulation test episodes, a deterministic every-k-th subset), one planner, every metric of
// SPEC section 7 pooled over the windows, and the mean wall time per plan.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/planner.h"

namespace sage {

// Indices of the every-k-th subset of n items: k = ceil(n / subset), items 0, k, 2k, ... (at
// most `subset`); all of them when subset <= 0 or subset >= n.
std::vector<int64_t> EveryKthSubset(int64_t n, int subset);

// The seed of the plan of window `index` of a cell with base seed `seed` (SplitMix64).
uint64_t WindowPlanSeed(uint64_t seed, int64_t index);

struct TableCellRunnerOptions {
  std::string data_root = "data";
  std::string cache_dir;  // empty: $SAGE_CACHE_DIR or .cache/sage
  std::ostream* log = nullptr;
};

// Runs cell configs as written by TableCells:
//   {"data": {"source": "dataset", "dataset", "pseudo_roles", "num_robots"} or
//            {"source": "sim", "episode_set", "episode_split", "episodes", "episode_seed",
//             "robots", "entities", "max_entities"},
//    "planner": {"name": "sage" | "constant_velocity" | "constant_velocity_goal" |
//                "social_force", SAGE options of SagePlannerConfig, "checkpoint_key"},
//    "subset": windows (every k-th), "seed": base plan seed}
// and returns {"metrics": {name: value or null}, "windows": evaluated, "windows_total": of the
// split, "subset_rule": text, "planner": name}. Metrics are MetricNames() plus "Runtime" (mean
// ms per Plan call). Loaded datasets are kept for the next cell of the same source.
class TableCellRunner {
 public:
  explicit TableCellRunner(TableCellRunnerOptions options);
  nlohmann::json Run(const nlohmann::json& cell_config);

 private:
  const std::vector<SceneWindow>& DatasetWindows(const nlohmann::json& data);
  std::unique_ptr<Planner> MakeCellPlanner(const nlohmann::json& planner) const;

  TableCellRunnerOptions options_;
  std::map<std::string, std::vector<SceneWindow>> datasets_;
};

}  // namespace sage
