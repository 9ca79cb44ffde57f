// sage_tables: one of the paper's tables (Sec. V, Appendix A) open loop, from its definition in
// experiments/configs/tables/<name>.json, as resumable shards; writes CSV, markdown (ours beside
// the paper's values) and the table's plot. Run from the repository root:
//   sage_tables --table main --out runs/tables/main [--shard i/N] [--merge] [--subset N]
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/code_version.h"
#include "common/command_line.h"
#include "common/git_revision.h"
#include "experiments/lib/shard_runner.h"
#include "experiments/lib/table_cell.h"
#include "experiments/lib/table_report.h"
#include "experiments/lib/table_spec.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/runtime.h"

namespace {

std::string Provenance(const sage::TableSpec& spec, const sage::RuntimeReport& runtime,
                       int code_versions) {
  std::ostringstream out;
  out << "Produced by `sage_tables --table " << spec.name << "` (git " << sage::GitRevision()
      << ", " << runtime.summary() << "; runtimes are CPU wall time per plan on this machine).";
  if (code_versions > 1) {
    out << " Cells of " << code_versions << " code versions, merged with --any-code.";
  }
  if (!spec.checkpoints.empty()) {
    out << " Checkpoints:";
    for (const auto& [key, path] : spec.checkpoints) out << " `" << key << "` = `" << path << "`;";
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reproduce one of the paper's tables open loop (experiments/configs/tables)."};
  std::string table, out_dir, cells_dir, shard_text, config_dir = "experiments/configs/tables";
  std::vector<std::string> checkpoint_overrides;
  sage::TableOverrides overrides;
  sage::TableCellRunnerOptions runner_options;
  int threads = 0;
  bool merge_only = false, progress = false, list = false;
  app.add_option("--table", table, "table name (see --list) or a path to a table JSON");
  app.add_option("--out", out_dir, "output folder: cells/<key>.json, <table>.csv/.md/.png");
  app.add_option("--cells-dir", cells_dir,
                 "where cells/<key>.json live (default --out); tables may share one");
  app.add_option("--shard", shard_text, "run only shard i of N (i/N); merge later with --merge");
  app.add_flag("--merge", merge_only, "do not run cells: collect finished cells and write");
  sage::CellCodeCheck code;
  app.add_flag("--any-code", code.any_code,
               "reuse and merge finished cells of other code versions (a change that cannot "
               "touch the results)");
  // 0 would read as "not given" below (TableOverrides), so only values that override are taken.
  app.add_option("--subset", overrides.subset, "windows per cell (every k-th; overrides config)")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--samples", overrides.num_samples, "SAGE samples per plan (overrides config)")
      ->check(CLI::Range(1, sage::kMaxPlanSamples));
  app.add_option("--stride", overrides.stride, "SAGE reverse stride (overrides config)")
      ->check(CLI::Range(1, sage::kMaxPlanStride));
  app.add_option("--sampler", overrides.sampler, "SAGE reverse update: spec or ddim")
      ->check(CLI::IsMember({"spec", "ddim"}));
  app.add_option("--precision", overrides.precision, "SAGE denoiser projections: float32 or bf16")
      ->check(CLI::IsMember({"float32", "bf16"}));
  app.add_flag("--guidance-autograd", overrides.guidance_autograd,
               "SAGE: the guidance gradient through autograd instead of by hand (a check: equal "
               "within rounding)");
  app.add_option("--checkpoint", checkpoint_overrides, "KEY=PATH: replace a table checkpoint");
  app.add_option("--threads", threads, "CPU threads for LibTorch and OpenBLAS (0: all cores)")
      ->check(sage::ThreadCount());
  app.add_option("--config-dir", config_dir, "folder of the table definitions");
  app.add_option("--data-root", runner_options.data_root, "dataset root (default data)");
  app.add_option("--cache-dir", runner_options.cache_dir, "window cache folder");
  app.add_flag("--progress", progress, "a progress line per finished cell on stderr");
  app.add_flag("--list", list, "print the known table names and exit");
  if (const std::optional<int> status = sage::ParseCommandLine(app, argc, argv)) return *status;

  if (list) {
    for (const std::string& name : sage::TableNames()) std::cout << name << "\n";
    return 0;
  }
  try {
    if (table.empty() || out_dir.empty()) throw sage::TableError("--table and --out are required");
    for (const std::string& entry : checkpoint_overrides) {
      const size_t eq = entry.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size()) {
        throw sage::TableError("--checkpoint '" + entry + "': expected KEY=PATH");
      }
      overrides.checkpoints[entry.substr(0, eq)] = entry.substr(eq + 1);
    }
    const bool is_path = table.find('/') != std::string::npos ||
                         (table.size() > 5 && table.substr(table.size() - 5) == ".json");
    const std::string spec_path = is_path ? table : config_dir + "/" + table + ".json";
    // The command line first: a bad --shard is reported before the data are hashed.
    const sage::ShardSpec shard =
        shard_text.empty() ? sage::ShardSpec{} : sage::ParseShard(shard_text);
    sage::TableSpec spec = sage::LoadTableSpec(spec_path, overrides);
    sage::PinTableInputs(spec, runner_options.data_root);
    const sage::RuntimeReport runtime = sage::ConfigureRuntime(threads);
    runner_options.log = &std::cerr;
    const std::vector<sage::TableCell> cells = sage::TableCells(spec);
    if (cells_dir.empty()) cells_dir = out_dir;

    code.code_version = sage::ExecutableCodeVersion();
    if (!merge_only) {
      sage::TableCellRunner runner(runner_options);
      sage::ShardRunOptions options;
      options.out_dir = cells_dir;
      options.progress = progress;
      options.label = spec.name;
      options.code = code;
      const sage::ShardRunReport report = sage::RunShard(
          cells, shard, options,
          [&runner](const sage::TableCell& cell) { return runner.Run(cell.config); });
      std::cerr << "sage_tables: " << spec.name << " shard " << shard.index << "/" << shard.count
                << ": " << report.ran << " cells run (" << report.stale
                << " of them rerun: other code), " << report.skipped << " already finished, of "
                << report.assigned << "\n";
      if (!shard_text.empty()) return 0;  // merge separately once every shard is done
    }
    const std::vector<nlohmann::json> results =
        sage::CollectCellResults(cells, cells_dir, nullptr, code);
    const std::vector<sage::RowValues> rows = sage::AggregateRows(spec, cells, results);
    const auto paper = sage::LoadPaperValues(
        (std::filesystem::path(spec_path).parent_path() / "paper_values.json").string(), spec.name);
    const sage::TableFiles files = sage::WriteTableOutputs(
        spec, rows, paper, out_dir, Provenance(spec, runtime, sage::CountCodeVersions(results)));
    std::cerr << "sage_tables: wrote " << files.csv << ", " << files.markdown
              << (files.plot.empty() ? "" : ", " + files.plot) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::string message = e.what();
    std::cerr << "sage_tables: " << message.substr(0, message.find('\n')) << "\n";
    return 2;
  }
}
