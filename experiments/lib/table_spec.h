// The definition of one of the paper's tables (experiments/configs/tables/<name>.json): label and
// metric columns, rows of planner + data parts, checkpoints per dataset, the evaluated subset,
// and its expansion into the independent cells that the shard runner executes.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "experiments/lib/shard_runner.h"
#include "sage_core/data/dataset_spec.h"

namespace sage {

// Bad table definitions and failed table runs: one line naming the file and the field.
class TableError : public InputError {
 public:
  using InputError::InputError;
};

struct TableColumn {
  std::string name;    // as printed
  std::string metric;  // key of the cell metrics (after the row's metric_prefix); "Runtime" = ms
};

struct TableRow {
  std::string id;                             // stable: part of the cell keys
  std::map<std::string, std::string> labels;  // label column -> text
  bool quoted = false;                        // paper values only (a method we do not run)
  std::string metric_prefix;                  // e.g. "PHA-" for role-wise rows
  // One resolved cell config per part ({"data", "planner", "subset"}, see table_cell.h); the
  // row's values are the mean over its parts (scenes or seeds).
  std::vector<nlohmann::json> parts;
};

struct TableSpec {
  std::string name;
  std::string title;
  std::string paper_table;     // the paper's \label, e.g. tab:main_results
  std::string note;            // printed under the table (protocol, deviations)
  std::string aggregate_note;  // what the mean over a row's parts is (scenes, seeds)
  std::vector<std::string> label_columns;
  std::vector<TableColumn> columns;
  std::vector<TableRow> rows;
  std::map<std::string, std::string> checkpoints;  // checkpoint key -> path
  nlohmann::json plot;  // null, or {"kind": "lambda_curves" | "relative_improvement_bars", ...}
  // Windows per part (every k-th, k = ceil(n / subset)); 0 = all. A part's own "subset" wins.
  int subset = 0;
  std::string source_path;
};

// Changes applied to every row, for tests and quick runs; they become part of the cell
// configs, so an output folder never mixes runs with and without them.
struct TableOverrides {
  int subset = 0;                                  // > 0: windows per part
  int num_samples = 0;                             // > 0: SAGE samples
  int stride = 0;                                  // > 0: SAGE reverse stride
  std::string sampler;                             // non-empty: SAGE reverse update
  std::string precision;                           // non-empty: SAGE GEMM precision
  bool guidance_autograd = false;                  // the guidance gradient through autograd
  std::map<std::string, std::string> checkpoints;  // replaces the table's entries
  std::string every_checkpoint;                    // non-empty: this file for every key
};

// The JSON document of a table definition or the paper values (ReadJsonFile: duplicate keys
// refused); TableError "<file>: <why> (the <what>)".
nlohmann::json ReadTableJson(const std::string& path, const std::string& what);

// Reads a table definition; TableError "<file>: <field>: <problem>" on any bad field, unknown
// field, duplicate row id or a SAGE row without a checkpoint.
TableSpec LoadTableSpec(const std::string& path, const TableOverrides& overrides = {});
TableSpec ParseTableSpec(const nlohmann::json& json, const std::string& what,
                         const TableOverrides& overrides = {});

// The key of a cell: the first 16 hex digits of the SHA-256 of its config's JSON text (keys
// sorted), so that rows and tables with the same cell share one result.
std::string CellKey(const nlohmann::json& cell_config);

// The recorded dataset a part's "data" object names (source "dataset": dataset, pseudo_roles,
// num_robots), as the cell runner loads it and as PinTableInputs hashes it.
DatasetSpec TablePartDataset(const nlohmann::json& data);

// Pins every part to the content of its inputs, so that a cell key (and a finished cell) covers
// them: dataset parts get data.files_sha256 (DatasetCacheKey: the recordings' and auxiliary
// files' hashes under data_root and the window format), SAGE parts planner.checkpoint_sha256.
// Rerunning a table on other data or another checkpoint into the same folder then computes
// new cells instead of reusing the old ones. Throws TableError naming a missing file.
void PinTableInputs(TableSpec& spec, const std::string& data_root);

// One cell per distinct part config of the rows that are not quoted, in row order.
std::vector<TableCell> TableCells(const TableSpec& spec);

// The table names sage_tables knows (the files in experiments/configs/tables).
const std::vector<std::string>& TableNames();

}  // namespace sage
