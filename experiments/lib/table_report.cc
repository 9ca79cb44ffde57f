#include "experiments/lib/table_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/number_format.h"

namespace sage {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ReadMetric(const json& metrics, const std::string& key) {
  const auto it = metrics.find(key);
  if (it == metrics.end()) throw TableError("cell result has no metric '" + key + "'");
  return it->is_number() ? it->get<double>() : kNaN;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvNumber(double value) {
  if (!std::isfinite(value)) return "";
  return FormatNumber(value);
}

std::string PlotLabel(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::vector<std::string> StringList(const json& plot, const std::string& key,
                                    const std::string& what) {
  std::vector<std::string> out;
  if (!plot.contains(key) || !plot[key].is_array()) {
    throw TableError(what + ": plot." + key + ": must be a list of column names");
  }
  for (const json& v : plot[key]) {
    if (!v.is_string()) throw TableError(what + ": plot." + key + ": must hold strings");
    out.push_back(v);
  }
  return out;
}

std::string PlotString(const json& plot, const std::string& key, const std::string& what) {
  if (!plot.contains(key) || !plot[key].is_string()) {
    throw TableError(what + ": plot." + key + ": must be a string");
  }
  return plot[key];
}

void RunGnuplot(const std::string& script_path, const std::string& png_tmp,
                const std::string& png) {
  const std::string command = "gnuplot '" + script_path + "' 2>'" + script_path + ".err'";
  const int rc = std::system(command.c_str());
  if (rc != 0 || !fs::exists(png_tmp)) {
    std::ifstream err(script_path + ".err");
    std::string first;
    std::getline(err, first);
    throw TableError(script_path + ": gnuplot failed (exit " + std::to_string(rc) + ")" +
                     (first.empty() ? "" : ": " + first));
  }
  fs::rename(png_tmp, png);
}

// Fig. 3a: metrics against the guidance scale, two y axes.
std::string LambdaCurves(const TableSpec& spec, const std::vector<RowValues>& rows,
                         const std::string& base) {
  const std::string x_column = PlotString(spec.plot, "x", spec.source_path);
  const std::vector<std::string> left = StringList(spec.plot, "left", spec.source_path);
  const std::vector<std::string> right = StringList(spec.plot, "right", spec.source_path);
  std::ostringstream data;
  data << "# " << x_column;
  for (const auto& m : left) data << " " << m;
  for (const auto& m : right) data << " " << m;
  data << "\n";
  for (const RowValues& r : rows) {
    if (r.row->quoted) continue;
    data << r.row->labels.at(x_column);
    for (const auto& m : left) data << " " << CsvNumber(r.mean.at(m));
    for (const auto& m : right) data << " " << CsvNumber(r.mean.at(m));
    data << "\n";
  }
  WriteFileAtomically(base + ".dat", data.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 font 'Sans,11'\n"
     << "set output '" << base << ".png.tmp'\n"
     << "set title \"" << PlotLabel(spec.title) << "\"\n"
     << "set xlabel 'guidance scale lambda'\nset ylabel 'rate'\nset y2label '"
     << PlotLabel(right.front()) << "'\nset ytics nomirror\nset y2tics\nset grid\n"
     << "set key outside bottom center horizontal\n"
     << "plot ";
  int column = 2;
  bool first = true;
  for (const auto& m : left) {
    gp << (first ? "" : ", ") << "'" << base << ".dat' using 1:" << column++
       << " with linespoints lw 2 title '" << m << "' axes x1y1";
    first = false;
  }
  for (const auto& m : right) {
    gp << ", '" << base << ".dat' using 1:" << column++ << " with linespoints lw 2 dt 2 title '"
       << m << " (right)' axes x1y2";
  }
  gp << "\n";
  WriteFileAtomically(base + ".gp", gp.str());
  RunGnuplot(base + ".gp", base + ".png.tmp", base + ".png");
  return base + ".png";
}

// Fig. 3b: relative improvement of the treated rows over the baseline rows of the same group,
// per part (seed), mean and standard deviation over parts.
std::string RelativeImprovementBars(const TableSpec& spec, const std::vector<RowValues>& rows,
                                    const std::string& base) {
  const std::string what = spec.source_path;
  const std::string group = PlotString(spec.plot, "group", what);
  const std::string pair = PlotString(spec.plot, "pair", what);
  const std::string baseline = PlotString(spec.plot, "baseline", what);
  const std::string treated = PlotString(spec.plot, "treated", what);
  const std::vector<std::string> metrics = StringList(spec.plot, "metrics", what);
  std::set<std::string> higher;
  if (spec.plot.contains("higher_is_better")) {
    for (const auto& m : StringList(spec.plot, "higher_is_better", what)) higher.insert(m);
  }
  std::vector<std::string> groups;
  std::map<std::string, const RowValues*> base_rows, treated_rows;
  for (const RowValues& r : rows) {
    if (r.row->quoted) continue;
    const std::string g = r.row->labels.at(group);
    if (!base_rows.count(g) && !treated_rows.count(g)) groups.push_back(g);
    if (r.row->labels.at(pair) == baseline) base_rows[g] = &r;
    if (r.row->labels.at(pair) == treated) treated_rows[g] = &r;
  }
  std::ostringstream data;
  data << "# " << group;
  for (const auto& m : metrics) data << " " << m << "_mean " << m << "_sd";
  data << "\n";
  for (const std::string& g : groups) {
    if (!base_rows.count(g) || !treated_rows.count(g)) {
      throw TableError(what + ": plot: group " + g + " lacks a '" + baseline + "' or '" + treated +
                       "' row");
    }
    const RowValues& b = *base_rows[g];
    const RowValues& t = *treated_rows[g];
    if (b.parts.size() != t.parts.size()) {
      throw TableError(what + ": plot: group " + g + " has rows with different part counts");
    }
    data << g;
    for (const auto& m : metrics) {
      std::vector<double> gains;
      for (size_t p = 0; p < b.parts.size(); ++p) {
        const double vb = b.parts[p].at(m), vt = t.parts[p].at(m);
        const double sign = higher.count(m) ? -1.0 : 1.0;
        gains.push_back(vb != 0.0 ? 100.0 * sign * (vb - vt) / std::fabs(vb) : kNaN);
      }
      double mean = 0.0, var = 0.0;
      for (const double g2 : gains) mean += g2;
      mean /= static_cast<double>(gains.size());
      for (const double g2 : gains) var += (g2 - mean) * (g2 - mean);
      const double sd = gains.size() > 1 ? std::sqrt(var / (gains.size() - 1)) : 0.0;
      data << " " << (std::isfinite(mean) ? CsvNumber(mean) : "0") << " "
           << (std::isfinite(sd) ? CsvNumber(sd) : "0");
    }
    data << "\n";
  }
  WriteFileAtomically(base + ".dat", data.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 font 'Sans,11'\n"
     << "set output '" << base << ".png.tmp'\n"
     << "set title \"" << PlotLabel(spec.title) << "\"\n"
     << "set style data histograms\nset style histogram errorbars gap 1 lw 1\n"
     << "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset grid ytics\n"
     << "set xlabel '" << PlotLabel(group) << "'\n"
     << "set ylabel 'improvement of " << PlotLabel(treated) << " over " << PlotLabel(baseline)
     << " (%)'\nset key outside bottom center horizontal\n"
     << "plot ";
  for (size_t i = 0; i < metrics.size(); ++i) {
    gp << (i ? ", " : "") << "'" << base << ".dat' using " << 2 + 2 * i << ":" << 3 + 2 * i
       << (i == 0 ? ":xtic(1)" : "") << " title '" << metrics[i] << "'";
  }
  gp << "\n";
  WriteFileAtomically(base + ".gp", gp.str());
  RunGnuplot(base + ".gp", base + ".png.tmp", base + ".png");
  return base + ".png";
}

}  // namespace

std::string FormatValue(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), std::fabs(value) < 100.0 ? "%.4f" : "%.1f", value);
  return buffer;
}

std::vector<RowValues> AggregateRows(const TableSpec& spec, const std::vector<TableCell>& cells,
                                     const std::vector<json>& results) {
  if (cells.size() != results.size()) {
    throw TableError(spec.source_path + ": " + std::to_string(results.size()) + " results for " +
                     std::to_string(cells.size()) + " cells");
  }
  std::map<std::string, const json*> by_key;
  for (size_t i = 0; i < cells.size(); ++i) by_key[cells[i].key] = &results[i];
  std::vector<RowValues> rows;
  for (const TableRow& row : spec.rows) {
    RowValues values;
    values.row = &row;
    for (size_t p = 0; p < row.parts.size(); ++p) {
      const auto found = by_key.find(CellKey(row.parts[p]));
      if (found == by_key.end()) {
        throw TableError(spec.source_path + ": row " + row.id + " part " + std::to_string(p) +
                         " has no cell result");
      }
      const json& result = *found->second;
      std::map<std::string, double> part;
      for (const TableColumn& column : spec.columns) {
        part[column.name] = ReadMetric(result.at("metrics"), row.metric_prefix + column.metric);
      }
      values.parts.push_back(std::move(part));
      values.windows += result.at("windows").get<int64_t>();
      values.windows_total += result.at("windows_total").get<int64_t>();
      values.subset_rules.push_back(result.at("subset_rule"));
    }
    for (const TableColumn& column : spec.columns) {
      double mean = row.parts.empty() ? kNaN : 0.0;
      for (const auto& part : values.parts) mean += part.at(column.name);  // NaN stays NaN
      if (!values.parts.empty()) mean /= static_cast<double>(values.parts.size());
      double var = 0.0;
      for (const auto& part : values.parts) {
        var += (part.at(column.name) - mean) * (part.at(column.name) - mean);
      }
      values.mean[column.name] = mean;
      values.spread[column.name] =
          values.parts.size() > 1 ? std::sqrt(var / (values.parts.size() - 1)) : kNaN;
    }
    rows.push_back(std::move(values));
  }
  return rows;
}

std::map<std::string, std::map<std::string, double>> LoadPaperValues(const std::string& path,
                                                                     const std::string& table) {
  const json root = ReadTableJson(path, "paper values");
  std::map<std::string, std::map<std::string, double>> out;
  if (!root.is_object()) throw TableError(path + ": must be an object of tables");
  if (!root.contains(table)) return out;
  for (const auto& row : root[table].items()) {
    if (row.key() == "comment") continue;
    if (!row.value().is_object()) {
      throw TableError(path + ": " + table + "." + row.key() + ": must be an object");
    }
    for (const auto& cell : row.value().items()) {
      if (!cell.value().is_number() || !std::isfinite(cell.value().get<double>())) {
        throw TableError(path + ": " + table + "." + row.key() + "." + cell.key() +
                         ": must be a finite number");
      }
      out[row.key()][cell.key()] = cell.value();
    }
  }
  return out;
}

TableFiles WriteTableOutputs(const TableSpec& spec, const std::vector<RowValues>& rows,
                             const std::map<std::string, std::map<std::string, double>>& paper,
                             const std::string& out_dir, const std::string& provenance) {
  fs::create_directories(out_dir);
  const std::string base = (fs::path(out_dir) / spec.name).string();
  size_t max_parts = 0;
  for (const RowValues& r : rows) max_parts = std::max(max_parts, r.parts.size());
  auto paper_value = [&](const RowValues& r, const std::string& column) {
    const auto row = paper.find(r.row->id);
    if (row == paper.end()) return kNaN;
    const auto cell = row->second.find(column);
    return cell == row->second.end() ? kNaN : cell->second;
  };

  std::ostringstream csv;
  for (const std::string& label : spec.label_columns) csv << CsvField(label) << ",";
  csv << "source";
  for (const TableColumn& c : spec.columns) {
    csv << "," << CsvField(c.name) << "," << CsvField(c.name + " (paper)");
    if (max_parts > 1) csv << "," << CsvField(c.name + " sd");
  }
  csv << ",windows,windows_total,parts\n";
  for (const RowValues& r : rows) {
    for (const std::string& label : spec.label_columns) {
      csv << CsvField(r.row->labels.at(label)) << ",";
    }
    csv << (r.row->quoted ? "quoted from the paper" : "ours");
    for (const TableColumn& c : spec.columns) {
      csv << "," << (r.row->quoted ? "" : CsvNumber(r.mean.at(c.name))) << ","
          << CsvNumber(paper_value(r, c.name));
      if (max_parts > 1) csv << "," << (r.row->quoted ? "" : CsvNumber(r.spread.at(c.name)));
    }
    csv << "," << r.windows << "," << r.windows_total << "," << r.parts.size() << "\n";
  }
  WriteFileAtomically(base + ".csv", csv.str());

  std::ostringstream md;
  md << "## " << spec.name << ": " << spec.title << "\n\n";
  if (!spec.paper_table.empty()) md << "Paper: `" << spec.paper_table << "`. ";
  md << "Each cell: **ours** (paper); quoted rows are the paper's numbers only.\n\n|";
  for (const std::string& label : spec.label_columns) md << " " << label << " |";
  for (const TableColumn& c : spec.columns) md << " " << c.name << " |";
  md << "\n|";
  for (size_t i = 0; i < spec.label_columns.size() + spec.columns.size(); ++i) md << "---|";
  md << "\n";
  for (const RowValues& r : rows) {
    md << "|";
    for (const std::string& label : spec.label_columns) {
      md << " " << r.row->labels.at(label)
         << (r.row->quoted && &label == &spec.label_columns.back() ? " (quoted)" : "") << " |";
    }
    for (const TableColumn& c : spec.columns) {
      const double pv = paper_value(r, c.name);
      md << " " << (r.row->quoted ? "—" : FormatValue(r.mean.at(c.name)))
         << (std::isfinite(pv) ? " (" + FormatValue(pv) + ")" : "") << " |";
    }
    md << "\n";
  }
  md << "\n";
  int64_t windows = 0, total = 0;
  std::set<std::string> rules;
  for (const RowValues& r : rows) {
    windows += r.windows;
    total += r.windows_total;
    for (const auto& rule : r.subset_rules) rules.insert(rule);
  }
  md << "Evaluated " << windows << " of " << total << " windows (summed over cells)";
  std::set<int> subsets;
  for (const TableRow& row : spec.rows) {
    for (const json& part : row.parts) subsets.insert(part.at("subset").get<int>());
  }
  subsets.erase(0);
  if (!subsets.empty()) {
    md << "; deterministic subsets (at most";
    for (const int s : subsets) md << (s == *subsets.begin() ? " " : " or ") << s;
    md << " windows per cell):";
    int shown = 0;
    for (const auto& rule : rules) {
      if (shown++ == 6) {
        md << " ...";
        break;
      }
      md << (shown > 1 ? ";" : "") << " " << rule;
    }
  }
  md << ".";
  if (!spec.aggregate_note.empty()) md << " " << spec.aggregate_note;
  md << "\n";
  if (!spec.note.empty()) md << "\n" << spec.note << "\n";
  if (!provenance.empty()) md << "\n" << provenance << "\n";
  WriteFileAtomically(base + ".md", md.str());

  TableFiles files{base + ".csv", base + ".md", ""};
  if (!spec.plot.is_null()) {
    const std::string kind =
        spec.plot["kind"].is_string() ? spec.plot["kind"].get<std::string>() : std::string();
    if (kind == "lambda_curves") {
      files.plot = LambdaCurves(spec, rows, base);
    } else if (kind == "relative_improvement_bars") {
      files.plot = RelativeImprovementBars(spec, rows, base);
    } else {
      throw TableError(spec.source_path + ": plot.kind: unknown '" + kind +
                       "' (lambda_curves, relative_improvement_bars)");
    }
  }
  return files;
}

}  // namespace sage
