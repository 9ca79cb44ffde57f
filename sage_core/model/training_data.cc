#include "sage_core/model/training_data.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "common/hash.h"
#include "common/json_reader.h"
#include "sage_core/data/dataset_cache.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/data/window_cache.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {

nlohmann::json ToJson(const DataConfig& c) {
  return {{"source", c.source},
          {"synthetic_windows", c.synthetic_windows},
          {"synthetic_robots", c.synthetic_robots},
          {"synthetic_entities", c.synthetic_entities},
          {"synthetic_seed", c.synthetic_seed},
          {"dataset", c.dataset},
          {"data_root", c.data_root},
          {"cache_dir", c.cache_dir},
          {"pseudo_roles", c.pseudo_roles},
          {"num_robots", c.num_robots},
          {"max_entities", c.max_entities},
          {"stride", c.stride},
          {"episode_set", c.episode_set},
          {"episode_split", c.episode_split},
          {"episodes", c.episodes},
          {"episode_seed", c.episode_seed},
          {"min_robots", c.min_robots},
          {"max_robots", c.max_robots},
          {"entities", c.entities},
          {"episode_steps", c.episode_steps},
          {"window_stride", c.window_stride},
          {"window_first_step", c.window_first_step},
          {"window_max_entities", c.window_max_entities},
          {"keep_fraction", c.keep_fraction},
          {"max_windows", c.max_windows},
          {"subsample_seed", c.subsample_seed}};
}

DataConfig DataConfigFromJson(const nlohmann::json& json, const std::string& what) {
  DataConfig c;
  JsonFields f(json, what, "data");
  f.String("source", c.source, true);
  if (c.source != "synthetic" && c.source != "dataset" && c.source != "sim") {
    f.Fail("source", "unknown source '" + c.source + "' (known: synthetic, dataset, sim)");
  }
  f.Int("synthetic_windows", c.synthetic_windows, 1, 10000000);
  f.Int("synthetic_robots", c.synthetic_robots, 1, 1000);
  f.Int("synthetic_entities", c.synthetic_entities, 0, 1000);
  f.UInt64("synthetic_seed", c.synthetic_seed);
  f.String("dataset", c.dataset, c.source == "dataset");
  f.String("data_root", c.data_root);
  f.String("cache_dir", c.cache_dir);
  f.String("pseudo_roles", c.pseudo_roles);
  f.Int("num_robots", c.num_robots, 1, 1000);
  f.Int("max_entities", c.max_entities, -1, 10000);
  f.Int("stride", c.stride, 1, 10000);
  f.String("episode_set", c.episode_set);
  f.String("episode_split", c.episode_split);
  f.Int("episodes", c.episodes, 1, 10000000);
  f.UInt64("episode_seed", c.episode_seed);
  f.Int("min_robots", c.min_robots, 1, 1000);
  f.Int("max_robots", c.max_robots, 1, 1000);
  f.Int("entities", c.entities, 0, 10000);
  f.Int("episode_steps", c.episode_steps, 20, 100000);
  f.Int("window_stride", c.window_stride, 1, 10000);
  f.Int("window_first_step", c.window_first_step, 0, 7);
  f.Int("window_max_entities", c.window_max_entities, 0, 10000);
  f.Double("keep_fraction", c.keep_fraction, 1e-9, 1.0);
  f.Int64("max_windows", c.max_windows, 0, INT64_MAX);
  f.UInt64("subsample_seed", c.subsample_seed);
  f.RejectUnknown();
  if (c.min_robots > c.max_robots) f.Fail("min_robots", "must not exceed data.max_robots");
  return c;
}

std::vector<int64_t> SubsampleIndices(int64_t n, double keep_fraction, int64_t max_windows,
                                      uint64_t seed) {
  std::vector<int64_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  int64_t keep = static_cast<int64_t>(keep_fraction * static_cast<double>(n) + 1e-9);
  if (keep_fraction >= 1.0) keep = n;
  if (max_windows > 0) keep = std::min(keep, max_windows);
  if (keep >= n) return all;
  std::mt19937_64 rng(seed);
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(keep);
  std::sort(all.begin(), all.end());
  return all;
}

std::string HashWindows(const std::vector<SceneWindow>& windows) {
  return Sha256Hex(EncodeWindows(windows));
}

TrainingData LoadTrainingData(const DataConfig& c, std::ostream* log, const SimWindowSource& sim) {
  TrainingData data;
  std::string description;
  if (c.source == "synthetic") {
    SyntheticOptions options;
    options.num_windows = c.synthetic_windows;
    options.robots = c.synthetic_robots;
    options.entities = c.synthetic_entities;
    options.seed = c.synthetic_seed;
    data.windows = MakeSyntheticWindows(options);
    description = "synthetic (" + std::to_string(c.synthetic_robots) + " robots, " +
                  std::to_string(c.synthetic_entities) + " entities, seed " +
                  std::to_string(c.synthetic_seed) + ")";
  } else if (c.source == "dataset") {
    DatasetSpec spec = ParseDatasetSource(c.dataset);
    if (!c.pseudo_roles.empty()) {
      const auto roles = ParsePseudoRoleStrategy(c.pseudo_roles);
      if (!roles) throw ModelError("data.pseudo_roles: unknown strategy '" + c.pseudo_roles + "'");
      spec.roles = *roles;
    }
    spec.num_robots = c.num_robots;
    spec.max_entities = c.max_entities;
    spec.stride = c.stride;
    ValidateSpec(spec);
    CacheOptions cache;
    cache.cache_dir = ResolveCacheDir(c.cache_dir);
    cache.warnings = log;
    LoadedDataset loaded = LoadOrBuildDataset(spec, c.data_root, cache);
    if (log != nullptr) {
      *log << "data: " << SourceName(spec) << ": " << loaded.windows.size() << " windows "
           << (loaded.from_cache ? "from cache " : "built, cached at ") << loaded.cache_path
           << "\n";
    }
    data.windows = std::move(loaded.windows);
    description = CanonicalSpec(spec);
  } else {
    if (!sim) throw ModelError("data.source 'sim': this program has no simulation source");
    data.windows = sim(c, description);
  }
  const int64_t total = static_cast<int64_t>(data.windows.size());
  if (total == 0) throw ModelError("data: the source '" + description + "' has no windows");
  const std::vector<int64_t> keep =
      SubsampleIndices(total, c.keep_fraction, c.max_windows, c.subsample_seed);
  if (static_cast<int64_t>(keep.size()) < total) {
    std::vector<SceneWindow> kept;
    kept.reserve(keep.size());
    for (int64_t i : keep) kept.push_back(std::move(data.windows[i]));
    data.windows = std::move(kept);
  }
  data.description = description + ", " + std::to_string(data.windows.size()) + " of " +
                     std::to_string(total) + " windows";
  data.hash = HashWindows(data.windows);
  return data;
}

}  // namespace sage
