// sage_embodied: runs the embodied suite (every planner closed loop in MuJoCo on generated scenes
// and SDD replays), one shard at a time and resumably, and merges the cells into tables.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/code_version.h"
#include "common/command_line.h"
#include "common/hash.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "experiments/lib/embodied_aggregate.h"
#include "experiments/lib/embodied_suite.h"
#include "experiments/lib/shard_runner.h"
#include "sage_core/runtime.h"
#include "world/scenario.h"

namespace {

constexpr int kBadInput = 2;

int Error(const std::string& message, int code) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n') c = ' ';
  }
  std::fprintf(stderr, "sage_embodied: %s\n", line.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs the embodied suite of a config: each cell is one closed-loop MuJoCo episode (planner x "
      "scene set x N_r x seed) written as <out>/cells/<key>.json; a rerun skips the cells this "
      "code finished. "
      "Without --shard (or with --merge) the tables are written to <out>/embodied.md and CSVs."};
  std::string config_path, out_dir, shard_text = "0/1", checkpoint;
  std::string data_root = std::string(SAGE_SOURCE_DIR) + "/data";
  bool merge = false, progress = false;
  int threads = 1;
  app.add_option("--config", config_path, "suite JSON (experiments/configs/embodied_*.json)")
      ->required();
  app.add_option("--out", out_dir, "output folder")->required();
  auto* shard_option = app.add_option("--shard", shard_text, "run shard i of N (i/N)");
  app.add_flag("--merge", merge, "only collect the finished cells and write the tables");
  bool partial = false;
  app.add_flag("--partial", partial,
               "with --merge: tables of the cells finished so far (the report says how many)");
  app.add_option("--checkpoint", checkpoint, "SAGE checkpoint (required by sage* planners)");
  app.add_option("--threads", threads, "CPU threads of the planner (0: all cores)")
      ->check(sage::ThreadCount())
      ->capture_default_str();
  app.add_option("--data-root", data_root, "folder holding sdd/")->capture_default_str();
  app.add_flag("--progress", progress, "progress line on stderr");
  sage::CellCodeCheck code;
  app.add_flag("--any-code", code.any_code,
               "reuse and merge finished cells of other code versions (a change that cannot "
               "touch the results)");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  try {
    const sage::ShardSpec shard = sage::ParseShard(shard_text);
    const sage::EmbodiedSuiteConfig config = sage::LoadEmbodiedSuiteConfig(config_path);
    std::string checkpoint_sha;
    if (!checkpoint.empty()) {
      try {
        checkpoint_sha = sage::Sha256File(checkpoint);  // checks that it is a regular file
      } catch (const sage::InputError& e) {
        throw std::invalid_argument(std::string("--checkpoint: ") + e.what());
      }
    }
    const std::vector<sage::TableCell> cells = sage::EmbodiedCells(config, checkpoint_sha);
    code.code_version = sage::ExecutableCodeVersion();
    if (!merge) {
      // Data the suite names must exist before any cell runs: a missing file would otherwise
      // become cells "without a scene" and a table with holes.
      if (std::find(config.scene_sets.begin(), config.scene_sets.end(), "sdd") !=
          config.scene_sets.end()) {
        std::vector<std::string> files = config.sdd_files;
        files.push_back("sdd/from_raw/track_box_sizes.csv");
        for (size_t i = 0; i < files.size(); ++i) {
          try {
            sage::CheckInputFile(data_root + "/" + files[i], sage::kMaxTextInputBytes);
          } catch (const sage::InputError& e) {
            throw std::invalid_argument(config_path + ": " +
                                        (i < config.sdd_files.size()
                                             ? "sdd.files[" + std::to_string(i) + "]"
                                             : std::string("(the SDD box sizes)")) +
                                        ": " + e.what() + " (--data-root " + data_root + ")");
          }
        }
      }
      sage::ConfigureRuntime(threads);
      sage::EmbodiedRunContext context;
      context.checkpoint = checkpoint;
      context.data_root = data_root;
      context.episodes_dir = out_dir + "/episodes";
      const sage::ShardRunReport report = sage::RunShard(
          cells, shard, {out_dir, progress, "embodied " + config.name, code},
          [&](const sage::TableCell& cell) { return sage::RunEmbodiedCell(cell, context); });
      std::printf("shard %d/%d: %d cells, %d already done, %d run (%d of them rerun: other code)\n",
                  shard.index, shard.count, report.assigned, report.skipped, report.ran,
                  report.stale);
      if (*shard_option && shard.count > 1) return 0;  // the merge comes after every shard
    }
    std::vector<std::string> missing;
    const std::vector<nlohmann::json> results =
        sage::CollectCellResults(cells, out_dir, partial ? &missing : nullptr, code);
    std::string title = missing.empty()
                            ? config.name
                            : config.name + " (partial: " + std::to_string(results.size()) +
                                  " of " + std::to_string(cells.size()) + " cells)";
    if (const int versions = sage::CountCodeVersions(results); versions > 1) {
      title += " (cells of " + std::to_string(versions) + " code versions, merged with --any-code)";
    }
    sage::WriteEmbodiedReports(results, out_dir, title);
    int failed = 0, no_scene = 0;
    for (const auto& r : results) {
      if (r["status"] != "failed") continue;
      const bool scene = r.value("failure", std::string()).rfind("scene: ", 0) == 0;
      ++(scene ? no_scene : failed);
    }
    std::printf(
        "%zu cells (%d failed episodes, %d without a scene): tables in %s/embodied.md and "
        "%s/embodied_*.csv\n",
        results.size(), failed, no_scene, out_dir.c_str(), out_dir.c_str());
    return 0;
  } catch (const sage::EmbodiedConfigError& e) {
    return Error(e.what(), kBadInput);
  } catch (const sage::InputError& e) {
    return Error(e.what(), kBadInput);
  } catch (const std::invalid_argument& e) {
    return Error(e.what(), kBadInput);
  } catch (const std::exception& e) {
    return Error(std::string("error: ") + e.what(), 1);
  }
}
