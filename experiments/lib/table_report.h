// Turns the finished cells of a table into its rows (mean and spread over each row's parts),
// writes them as CSV and markdown beside the paper's values, and draws the table's plot
// (the paper's Fig. 3a lambda curves or Fig. 3b relative-improvement bars) with gnuplot.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/lib/table_spec.h"

namespace sage {

struct RowValues {
  const TableRow* row = nullptr;
  std::map<std::string, double> mean;    // column name -> mean over parts (NaN: undefined)
  std::map<std::string, double> spread;  // column name -> sample standard deviation (n > 1)
  std::vector<std::map<std::string, double>> parts;  // column name -> value, per part
  int64_t windows = 0;                               // evaluated windows, summed over parts
  int64_t windows_total = 0;              // windows of the full splits, summed over parts
  std::vector<std::string> subset_rules;  // one per part
};

// `results` of `cells` (TableCells order, as CollectCellResults returns them). Quoted rows get
// no values.
std::vector<RowValues> AggregateRows(const TableSpec& spec, const std::vector<TableCell>& cells,
                                     const std::vector<nlohmann::json>& results);

// The paper's values of this table: row id -> column name -> value, from
// experiments/configs/tables/paper_values.json ({"<table>": {"<row id>": {...}}}). A table
// without an entry gives an empty map. TableError on a malformed file.
std::map<std::string, std::map<std::string, double>> LoadPaperValues(const std::string& path,
                                                                     const std::string& table);

struct TableFiles {
  std::string csv, markdown, plot;  // plot empty when the table has none
};

// Writes <out_dir>/<name>.csv and <name>.md atomically and, when the spec has a plot,
// <name>.png (and its gnuplot data and script beside it). TableError when gnuplot fails.
TableFiles WriteTableOutputs(const TableSpec& spec, const std::vector<RowValues>& rows,
                             const std::map<std::string, std::map<std::string, double>>& paper,
                             const std::string& out_dir, const std::string& provenance);

// "%.4f" below 100 in magnitude, "%.1f" above; "n/a" for NaN.
std::string FormatValue(double value);

}  // namespace sage
