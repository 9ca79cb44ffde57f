#include "experiments/lib/shard_runner.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.h"
#include "common/duration_text.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

bool UsableKey(const std::string& key) {
  if (key.empty() || key[0] == '.') return false;
  for (const char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '=' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void CheckKeys(const std::vector<TableCell>& cells) {
  std::set<std::string> seen;
  for (const TableCell& cell : cells) {
    if (!UsableKey(cell.key)) {
      throw std::invalid_argument("table cell key '" + cell.key +
                                  "': use only letters, digits and . _ = -");
    }
    if (!seen.insert(cell.key).second) {
      throw std::invalid_argument("table cell key '" + cell.key + "' appears twice");
    }
  }
}

// A finished cell's result; a file that does not parse (written by something else: the runner
// writes atomically) throws naming it.
nlohmann::json ReadResult(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the cell result");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a cell result (" + e.what() +
                             "); delete it and rerun its shard");
  }
}

}  // namespace

ShardSpec ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  ShardSpec shard;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used_index = 0, used_count = 0;
    shard.index = std::stoi(text.substr(0, slash), &used_index);
    shard.count = std::stoi(text.substr(slash + 1), &used_count);
    if (used_index != slash || used_count != text.size() - slash - 1) {
      throw std::invalid_argument("trailing characters");
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard '" + text + "': expected i/N, for example 0/4");
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw std::invalid_argument("--shard '" + text + "': need 0 <= i < N");
  }
  return shard;
}

std::string CellResultPath(const std::string& out_dir, const TableCell& cell) {
  return (fs::path(out_dir) / "cells" / (cell.key + ".json")).string();
}

bool CellCodeCheck::Accepts(const nlohmann::json& result) const {
  if (code_version.empty() || any_code) return true;
  const auto it = result.find("code_version");
  return it != result.end() && it->is_string() && it->get<std::string>() == code_version;
}

int CountCodeVersions(const std::vector<nlohmann::json>& results) {
  std::set<std::string> versions;
  for (const nlohmann::json& r : results) {
    const auto it = r.find("code_version");
    versions.insert(it != r.end() && it->is_string() ? it->get<std::string>() : "");
  }
  return static_cast<int>(versions.size());
}

ShardRunReport RunShard(const std::vector<TableCell>& cells, const ShardSpec& shard,
                        const ShardRunOptions& options,
                        const std::function<nlohmann::json(const TableCell&)>& run_cell) {
  CheckKeys(cells);
  fs::create_directories(fs::path(options.out_dir) / "cells");
  std::vector<const TableCell*> todo;
  ShardRunReport report;
  for (size_t p = 0; p < cells.size(); ++p) {
    if (static_cast<int>(p % static_cast<size_t>(shard.count)) != shard.index) continue;
    ++report.assigned;
    const std::string path = CellResultPath(options.out_dir, cells[p]);
    if (!fs::exists(path)) {
      todo.push_back(&cells[p]);
    } else if (options.code.Accepts(ReadResult(path))) {
      ++report.skipped;
    } else {
      ++report.stale;
      todo.push_back(&cells[p]);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  for (const TableCell* cell : todo) {
    nlohmann::json result = run_cell(*cell);
    result["key"] = cell->key;
    result["config"] = cell->config;
    if (!options.code.code_version.empty()) result["code_version"] = options.code.code_version;
    WriteFileAtomically(CellResultPath(options.out_dir, *cell), result.dump(1) + "\n");
    ++report.ran;
    if (options.progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = report.ran / std::max(elapsed, 1e-9);
      const double eta = (static_cast<double>(todo.size()) - report.ran) / rate;
      std::fprintf(stderr,
                   "[%s] shard %d/%d: %d/%zu cells (%d done before, %d rerun: other code)  %.2f "
                   "cells/min  ETA %s\n",
                   options.label.c_str(), shard.index, shard.count, report.ran, todo.size(),
                   report.skipped, report.stale, rate * 60.0, DurationText(eta).c_str());
    }
  }
  return report;
}

std::vector<nlohmann::json> CollectCellResults(const std::vector<TableCell>& cells,
                                               const std::string& out_dir,
                                               std::vector<std::string>* missing_out,
                                               const CellCodeCheck& code) {
  CheckKeys(cells);
  std::vector<nlohmann::json> results;
  std::vector<std::string> missing;
  for (const TableCell& cell : cells) {
    const std::string path = CellResultPath(out_dir, cell);
    if (!fs::exists(path)) {
      missing.push_back(cell.key);
      continue;
    }
    nlohmann::json result = ReadResult(path);
    if (result.value("config", nlohmann::json()) != cell.config) {
      throw std::runtime_error(path + ": config: differs from the table's cell '" + cell.key +
                               "'; use a fresh --out folder after changing a table");
    }
    if (!code.Accepts(result)) {
      throw std::runtime_error(path + ": code_version: run by other code (" +
                               result.value("code_version", std::string("none recorded")) +
                               ") than this program (" + code.code_version +
                               "); rerun its shard, or merge with --any-code if the change cannot "
                               "touch the results");
    }
    results.push_back(std::move(result));
  }
  if (missing_out != nullptr) {
    *missing_out = std::move(missing);
    return results;
  }
  if (!missing.empty()) {
    std::ostringstream what;
    what << out_dir << ": " << missing.size() << " of " << cells.size()
         << " cells have no result yet (";
    for (size_t i = 0; i < missing.size() && i < 5; ++i) what << (i ? ", " : "") << missing[i];
    if (missing.size() > 5) what << ", ...";
    what << "); run the missing shards first";
    throw std::runtime_error(what.str());
  }
  return results;
}

}  // namespace sage
