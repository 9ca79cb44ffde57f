// Runs the cells of an experiment table as independent shards that survive being killed: each
// finished cell is one JSON file written atomically, so a rerun of the same code skips it and a
// merge reads them all. Works unchanged under GNU parallel (`--shard {}/N`) or a Slurm array
// (`$SLURM_ARRAY_TASK_ID`).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sage {

// Shard `index` of `count` (0 <= index < count) takes the cells whose position p satisfies
// p % count == index.
struct ShardSpec {
  int index = 0;
  int count = 1;
};

// "i/N". Throws std::invalid_argument naming `text` when it is not a shard.
ShardSpec ParseShard(const std::string& text);

// One cell of a table: a key that is stable across runs (it names the result file, so only
// [A-Za-z0-9._=-] are allowed) and the configuration it runs with.
struct TableCell {
  std::string key;
  nlohmann::json config;
};

// Which finished results a run may reuse: those of the same code (common/code_version.h), so that
// a rerun after a code change recomputes its cells instead of mixing old results into a table.
struct CellCodeCheck {
  std::string code_version;  // written into every result as "code_version"; empty: not checked
  // Reuse and merge results of any code (a change known not to touch the results, such as
  // documentation); the merge then says how many code versions its cells came from.
  bool any_code = false;

  // True when `result` may be reused under this check.
  bool Accepts(const nlohmann::json& result) const;
};

struct ShardRunOptions {
  std::string out_dir;   // results in <out_dir>/cells/<key>.json
  bool progress = true;  // a progress line (done/total, rate, ETA) on stderr
  std::string label;     // shown in the progress line
  CellCodeCheck code;
};

struct ShardRunReport {
  int assigned = 0;  // cells of this shard
  int skipped = 0;   // already finished before this run, by the same code
  int stale = 0;     // finished before by other code, so run again (counted in `ran` too)
  int ran = 0;
};

// Runs `run_cell` on every cell of `shard` that has no result of this code yet (options.code) and
// writes each result (the returned JSON, with "key", "config" and "code_version" added)
// atomically, replacing a stale one. Throws std::invalid_argument for duplicate or unusable keys;
// exceptions from run_cell propagate (finished cells stay written).
ShardRunReport RunShard(const std::vector<TableCell>& cells, const ShardSpec& shard,
                        const ShardRunOptions& options,
                        const std::function<nlohmann::json(const TableCell&)>& run_cell);

// Path of a cell's result file.
std::string CellResultPath(const std::string& out_dir, const TableCell& cell);

// The results of all cells in cell order. Throws std::runtime_error listing the missing cells
// (at most five, then a count), naming a result whose config differs from the cell's (a table
// definition changed under an old output folder) or one that `code` does not accept (run by other
// code). With `missing`, cells without a result are listed there instead (a partial merge of a
// run still in progress).
std::vector<nlohmann::json> CollectCellResults(const std::vector<TableCell>& cells,
                                               const std::string& out_dir,
                                               std::vector<std::string>* missing = nullptr,
                                               const CellCodeCheck& code = {});

// How many distinct "code_version" values `results` carry (a result without one counts as one).
int CountCodeVersions(const std::vector<nlohmann::json>& results);

}  // namespace sage
