// Where the training windows come from: synthetic scenes (tests), ETH/UCY and SDD datasets
// (sage_core/data, cached), or controlled-simulation episodes generated in process
// (sage_core/sim); optional seeded subsampling, and a SHA-256 of the windows actually used.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "sage_core/data/window.h"

namespace sage {

struct DataConfig {
  std::string source = "synthetic";  // synthetic | dataset | sim

  // synthetic
  int synthetic_windows = 1024;
  int synthetic_robots = 1;
  int synthetic_entities = 8;
  uint64_t synthetic_seed = 1;

  // dataset: "eth_ucy/<scene>/<split>" or "sdd/<raw|multiclass>/<split>" (ParseDatasetSource)
  std::string dataset;
  std::string data_root = "data";  // relative paths are relative to the working directory
  std::string cache_dir;           // empty: $SAGE_CACHE_DIR or .cache/sage
  std::string pseudo_roles;        // ETH/UCY: speed_threshold (default), speed_quantile, all_pha
  int num_robots = 1;              // N_r of multi-robot proxy windows
  int max_entities = -1;           // -1: the dataset default (8 ETH/UCY, 12 SDD)
  int stride = 1;                  // t0 stride

  // sim: episodes 0 .. episodes-1 of the episode generator
  std::string episode_set = "controlled";  // controlled | socialgym
  std::string episode_split = "train";
  int episodes = 8192;
  uint64_t episode_seed = 0;
  int min_robots = 3;
  int max_robots = 3;
  int entities = 50;
  int episode_steps = 20;  // recorded points per episode at 0.4 s
  int window_stride = 1;
  int window_first_step = 7;  // ScenarioWindowOptions::first_step: 0 adds standing starts
  int window_max_entities = 50;

  // Subsampling: keep_fraction of the windows (then at most max_windows), chosen by a shuffle
  // with subsample_seed and kept in their original order.
  double keep_fraction = 1.0;
  int64_t max_windows = 0;  // 0: no cap
  uint64_t subsample_seed = 7;
};

nlohmann::json ToJson(const DataConfig& config);
DataConfig DataConfigFromJson(const nlohmann::json& json, const std::string& what);

struct TrainingData {
  std::vector<SceneWindow> windows;
  std::string description;  // one line: source and window count
  std::string hash;         // SHA-256 of the encoded windows (bit for bit)
};

// Windows of the "sim" source (the model library does not link the simulator; the training
// program supplies this from sage_core/sim), and a one-line description of them.
using SimWindowSource =
    std::function<std::vector<SceneWindow>(const DataConfig& config, std::string& description)>;

// Throws ModelError (or the data pipeline's DataError) with a one-line reason. Progress notes
// (cache use, timings) go to `log` when given.
TrainingData LoadTrainingData(const DataConfig& config, std::ostream* log = nullptr,
                              const SimWindowSource& sim = nullptr);

// Indices kept by the subsampling rule for n windows.
std::vector<int64_t> SubsampleIndices(int64_t n, double keep_fraction, int64_t max_windows,
                                      uint64_t seed);

// SHA-256 over the windows' canonical bytes (every double bit for bit).
std::string HashWindows(const std::vector<SceneWindow>& windows);

}  // namespace sage
