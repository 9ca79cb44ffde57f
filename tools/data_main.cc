// sage_data: builds or refreshes the dataset window caches and prints what they hold: windows
// per ETH/UCY scene and split, SDD windows and roles per split, multi-robot window counts per
// N_r, and how long building a cache takes against loading it.
#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "sage_core/data/data_error.h"
#include "sage_core/data/dataset.h"
#include "sage_core/data/dataset_cache.h"
#include "sage_core/data/dataset_stats.h"
#include "sage_core/data/phase_time.h"
#include "sage_core/data/window_cache.h"

namespace {

using sage::DatasetSpec;

constexpr const char* kEthUcyScenes[] = {"eth", "hotel", "univ", "zara1", "zara2"};
constexpr const char* kSplits[] = {"train", "val", "test"};

struct Settings {
  std::string data_root = std::string(SAGE_SOURCE_DIR) + "/data";
  std::string cache_dir;
  std::vector<std::string> sources;
  std::string sdd_protocols = "raw";
  std::vector<int> num_robots = {3, 6, 12};
  std::string roles = "speed_threshold";
  int stride = 1;
  int neighbours = -1;
  double range = 0.0;
  bool rebuild = false;
  bool time_build = false;
  bool json = false;
};

struct Report {
  DatasetSpec spec;
  sage::DatasetStats stats;
  std::string status;  // built, loaded, rebuilt
  std::string cache_path;
  std::uintmax_t cache_bytes = 0;
  sage::PhaseTime hash;
  std::optional<sage::PhaseTime> build;  // not measured when the cache was loaded
  std::optional<sage::PhaseTime> write;
  sage::PhaseTime load;
};

std::vector<DatasetSpec> SpecsOf(const Settings& s) {
  const auto strategy = sage::ParsePseudoRoleStrategy(s.roles);
  if (!strategy) {
    throw sage::DataError("--roles: '" + s.roles +
                          "' is not speed_threshold, speed_quantile or all_pha");
  }
  std::vector<std::string> sources = s.sources;
  if (sources.empty()) {
    for (const char* scene : kEthUcyScenes) {
      for (const char* split : kSplits)
        sources.push_back(std::string("eth_ucy/") + scene + "/" + split);
    }
    std::vector<std::string> protocols;
    if (s.sdd_protocols == "raw" || s.sdd_protocols == "both") protocols.push_back("raw");
    if (s.sdd_protocols == "multiclass" || s.sdd_protocols == "both")
      protocols.push_back("multiclass");
    if (protocols.empty() && s.sdd_protocols != "none") {
      throw sage::DataError("--sdd-protocol: '" + s.sdd_protocols +
                            "' is not raw, multiclass, both or none");
    }
    for (const std::string& protocol : protocols) {
      for (const char* split : kSplits) sources.push_back("sdd/" + protocol + "/" + split);
    }
  }
  std::vector<DatasetSpec> specs;
  for (const std::string& source : sources) {
    DatasetSpec spec = sage::ParseDatasetSource(source);
    spec.roles = *strategy;
    spec.stride = s.stride;
    spec.max_entities = s.neighbours;
    spec.entity_range = s.range;
    sage::ValidateSpec(spec);
    specs.push_back(spec);
  }
  // Multi-robot proxy windows are an SDD experiment (SPEC: SDD multi-robot, w_R2R = 1.0).
  const std::size_t single = specs.size();
  for (int n : s.num_robots) {
    for (std::size_t i = 0; i < single; ++i) {
      if (specs[i].family != sage::DatasetFamily::kSdd) continue;
      DatasetSpec multi = specs[i];
      multi.num_robots = n;
      sage::ValidateSpec(multi);
      specs.push_back(multi);
    }
  }
  return specs;
}

Report Process(const DatasetSpec& spec, const Settings& s) {
  sage::CacheOptions options;
  options.cache_dir = s.cache_dir;
  options.force_rebuild = s.rebuild;
  options.warnings = &std::cerr;
  const sage::LoadedDataset loaded = sage::LoadOrBuildDataset(spec, s.data_root, options);
  Report report;
  report.spec = spec;
  report.stats = sage::ComputeStats(loaded.windows);
  report.cache_path = loaded.cache_path;
  report.hash = loaded.hash;
  std::error_code error;
  report.cache_bytes = std::filesystem::file_size(loaded.cache_path, error);
  if (loaded.from_cache) {
    report.status = "loaded";
    report.load = loaded.load;
    if (s.time_build) {
      const sage::Stopwatch watch;
      const std::size_t n = sage::BuildDataset(spec, s.data_root).size();
      report.build = watch.Elapsed();
      if (n != loaded.windows.size()) {
        throw sage::DataError(loaded.cache_path + ": a fresh build differs from the cache");
      }
    }
    return report;
  }
  report.status = loaded.warning.empty() ? "built" : "rebuilt";
  report.build = loaded.build;
  report.write = loaded.write;
  // Time the load a training run would do next, from the cache just written.
  const sage::Stopwatch watch;
  const sage::CacheReadResult read = sage::ReadWindowCache(loaded.cache_path, loaded.key);
  report.load = watch.Elapsed();
  if (read.status != sage::CacheReadResult::Status::kLoaded) {
    throw sage::DataError("the cache just written cannot be read back: " + read.problem);
  }
  return report;
}

nlohmann::json TimeJson(const sage::PhaseTime& t) {
  return {{"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}};
}

// PHA, HNAA, SSAA: robot proxies are counted by the role of the agent they replay.
nlohmann::json RolesJson(const std::array<std::size_t, sage::kNumRoles>& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (sage::Role role : {sage::Role::kPha, sage::Role::kHnaa, sage::Role::kSsaa}) {
    j[std::string(sage::TraitsOf(role).name)] = counts[sage::RoleId(role)];
  }
  return j;
}

nlohmann::json ToJson(const Report& r) {
  nlohmann::json j;
  j["source"] = sage::SourceName(r.spec);
  j["spec"] = sage::CanonicalSpec(r.spec);
  j["num_robots"] = r.spec.num_robots;
  j["windows"] = r.stats.windows;
  j["recordings"] = r.stats.sources;
  j["robots"] = r.stats.robots;
  j["entities"] = r.stats.entities;
  j["robots_by_role"] = RolesJson(r.stats.robots_by_role);
  j["entities_by_role"] = RolesJson(r.stats.entities_by_role);
  j["entity_history_valid_fraction"] =
      r.stats.entity_history_steps > 0
          ? static_cast<double>(r.stats.entity_history_valid) / r.stats.entity_history_steps
          : 0.0;
  j["entity_future_valid_fraction"] =
      r.stats.entity_future_steps > 0
          ? static_cast<double>(r.stats.entity_future_valid) / r.stats.entity_future_steps
          : 0.0;
  j["cache"] = {{"status", r.status},
                {"path", r.cache_path},
                {"bytes", r.cache_bytes},
                {"hash", TimeJson(r.hash)},
                {"load", TimeJson(r.load)}};
  if (r.build) j["cache"]["build"] = TimeJson(*r.build);
  if (r.write) j["cache"]["write"] = TimeJson(*r.write);
  return j;
}

std::string RoleCounts(const std::array<std::size_t, sage::kNumRoles>& c) {
  char line[128];
  std::snprintf(line, sizeof(line), "%zu/%zu/%zu", c[0], c[1], c[2]);
  return line;
}

// Times as "wall/cpu" seconds.
std::string Seconds(const std::optional<sage::PhaseTime>& t) {
  if (!t) return "-";
  char text[48];
  std::snprintf(text, sizeof(text), "%.3f/%.3f", t->wall_s, t->cpu_s);
  return text;
}

void PrintTable(const std::vector<Report>& reports) {
  std::printf("%-22s %4s %8s %5s %19s %22s %15s %15s %15s %8s %s\n", "source", "N_r", "windows",
              "files", "robots PHA/HNAA/SSAA", "entities PHA/HNAA/SSAA", "build wall/cpu",
              "load wall/cpu", "key wall/cpu", "MiB", "cache");
  for (const Report& r : reports) {
    std::printf("%-22s %4d %8zu %5zu %19s %22s %15s %15s %15s %8.1f %s\n",
                sage::SourceName(r.spec).c_str(), r.spec.num_robots, r.stats.windows,
                r.stats.sources, RoleCounts(r.stats.robots_by_role).c_str(),
                RoleCounts(r.stats.entities_by_role).c_str(), Seconds(r.build).c_str(),
                Seconds(r.load).c_str(), Seconds(r.hash).c_str(),
                static_cast<double>(r.cache_bytes) / (1024.0 * 1024.0), r.status.c_str());
  }
  std::printf("times in seconds, wall clock / process CPU; key = hashing the source files\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Builds or refreshes the SAGE dataset window caches (ETH/UCY, SDD) and prints their "
      "statistics: windows per scene and split, roles, multi-robot windows per N_r, and the time "
      "to build each cache against loading it."};
  Settings s;
  app.add_option("--data-root", s.data_root, "folder holding eth_ucy/ and sdd/")
      ->capture_default_str();
  app.add_option("--cache-dir", s.cache_dir,
                 "cache folder (default: $SAGE_CACHE_DIR, else .cache/sage)");
  app.add_option("--source", s.sources,
                 "eth_ucy/<scene>/<split> or sdd/<raw|multiclass>/<split>; repeatable (default: "
                 "all ETH/UCY scenes and splits and the SDD splits of --sdd-protocol)");
  app.add_option("--sdd-protocol", s.sdd_protocols,
                 "SDD protocols for the default sources: raw, multiclass, both, none")
      ->capture_default_str();
  app.add_option("--num-robots", s.num_robots,
                 "N_r of the multi-robot SDD proxy windows (give 0 values with --num-robots=)")
      ->delimiter(',')
      ->expected(0, -1)
      ->capture_default_str();
  app.add_option("--roles", s.roles,
                 "ETH/UCY pseudo-roles: speed_threshold, speed_quantile, all_pha")
      ->capture_default_str();
  app.add_option("--stride", s.stride, "t0 stride in 0.4 s steps")->capture_default_str();
  app.add_option("--neighbours", s.neighbours,
                 "entities kept per window (-1: 8 for ETH/UCY, 12 for SDD)")
      ->capture_default_str();
  app.add_option("--range", s.range, "entities only within this distance of a robot (0: no limit)")
      ->capture_default_str();
  app.add_flag("--rebuild", s.rebuild, "rebuild every cache even when it is intact");
  app.add_flag("--time-build", s.time_build,
               "also time a fresh build when a cache was loaded (nothing is rewritten)");
  app.add_flag("--json", s.json, "print one JSON document instead of the table");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  try {
    std::vector<Report> reports;
    for (const DatasetSpec& spec : SpecsOf(s)) {
      reports.push_back(Process(spec, s));
      if (!s.json) {
        std::fprintf(stderr, "%s (N_r %d): %zu windows, %s\n", sage::SourceName(spec).c_str(),
                     spec.num_robots, reports.back().stats.windows, reports.back().status.c_str());
      }
    }
    if (s.json) {
      nlohmann::json out;
      out["data_root"] = s.data_root;
      out["cache_dir"] = sage::ResolveCacheDir(s.cache_dir);
      out["cache_format_version"] = sage::kWindowCacheFormatVersion;
      out["datasets"] = nlohmann::json::array();
      for (const Report& r : reports) out["datasets"].push_back(ToJson(r));
      std::cout << out.dump(2) << std::endl;
    } else {
      PrintTable(reports);
    }
  } catch (const std::exception& e) {
    std::cerr << "sage_data: error: " << e.what() << std::endl;
    return 2;
  }
  return 0;
}
