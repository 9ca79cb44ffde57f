#include "experiments/lib/table_spec.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/hash.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_reader.h"
#include "sage_core/data/dataset_cache.h"
#include "sage_core/data/dataset_spec.h"
#include "sage_core/data/pseudo_roles.h"
#include "sage_core/planners/sage_planner.h"

namespace sage {
namespace {

using nlohmann::json;

const std::set<std::string>& PlannerNamesKnown() {
  static const std::set<std::string> names = {"sage", "constant_velocity", "constant_velocity_goal",
                                              "social_force"};
  return names;
}

// Checks a data part and fills its defaults, so that the cell config says everything.
json ResolveData(const json& data, const std::string& what, const std::string& path) {
  JsonFields f(data, what, path);
  std::string source;
  f.String("source", source, /*required=*/true);
  json out = {{"source", source}};
  if (source == "dataset") {
    std::string dataset, roles = "speed_threshold";
    int num_robots = 1;
    f.String("dataset", dataset, true);
    f.String("pseudo_roles", roles);
    f.Int("num_robots", num_robots, 1, 64);
    if (!ParsePseudoRoleStrategy(roles)) f.Fail("pseudo_roles", "unknown strategy '" + roles + "'");
    if (dataset.rfind("eth_ucy/", 0) != 0 && dataset.rfind("sdd/", 0) != 0) {
      f.Fail("dataset", "'" + dataset + "' is neither eth_ucy/<scene>/<split> nor sdd/...");
    }
    out["dataset"] = dataset;
    out["pseudo_roles"] = roles;
    out["num_robots"] = num_robots;
  } else if (source == "sim") {
    std::string set = "controlled", split = "test";
    int episodes = 1024, robots = 3, entities = 50, max_entities = 50;
    uint64_t episode_seed = 0;
    f.String("episode_set", set);
    f.String("episode_split", split);
    f.Int("episodes", episodes, 1, 1 << 20);
    f.UInt64("episode_seed", episode_seed);
    f.Int("robots", robots, 1, 64);
    f.Int("entities", entities, 0, 1000);
    f.Int("max_entities", max_entities, 1, 1000);
    if (set != "controlled" && set != "socialgym")
      f.Fail("episode_set", "unknown set '" + set + "'");
    if (split != "train" && split != "test")
      f.Fail("episode_split", "unknown split '" + split + "'");
    out.update({{"episode_set", set},
                {"episode_split", split},
                {"episodes", episodes},
                {"episode_seed", episode_seed},
                {"robots", robots},
                {"entities", entities},
                {"max_entities", max_entities}});
  } else {
    f.Fail("source", "unknown source '" + source + "' (known: dataset, sim)");
  }
  f.RejectUnknown();
  return out;
}

// The checkpoint key a SAGE row uses when it names none: the model of the part's dataset.
// ETH/UCY roles are pseudo-labels, so windows built with another strategy than the default
// speed_threshold need a model trained on that strategy (the paper's task-conditioned
// checkpoints): eth_ucy/<scene>/<strategy>.
std::string AutoCheckpointKey(const json& data) {
  if (data["source"] == "sim") return "sim/" + data["episode_set"].get<std::string>();
  const std::string dataset = data["dataset"];
  if (dataset.rfind("sdd/", 0) == 0) return "sdd";
  const size_t second = dataset.find('/', 8);
  const std::string scene_key = dataset.substr(0, second);  // eth_ucy/<scene>
  const std::string roles = data["pseudo_roles"];
  return roles == "speed_threshold" ? scene_key : scene_key + "/" + roles;
}

json ResolvePlanner(json planner, const json& data, const TableSpec& spec,
                    const TableOverrides& overrides, const std::string& what,
                    const std::string& path) {
  if (!planner.is_object()) throw TableError(what + ": " + path + ": must be an object");
  const std::string name = planner.value("name", std::string());
  if (!PlannerNamesKnown().count(name)) {
    throw TableError(what + ": " + path + ".name: unknown planner '" + name +
                     "' (sage, constant_velocity, constant_velocity_goal, social_force)");
  }
  if (name != "sage") {
    for (const auto& item : planner.items()) {
      if (item.key() != "name") {
        throw TableError(what + ": " + path + "." + item.key() + ": not an option of " + name);
      }
    }
    return planner;
  }
  std::string key = planner.value("checkpoint", std::string("auto"));
  if (key == "auto") key = AutoCheckpointKey(data);
  std::string file;
  // spec.checkpoints already holds the command line's replacements (ParseTableSpec).
  if (!overrides.every_checkpoint.empty()) {
    file = overrides.every_checkpoint;
  } else if (const auto it = spec.checkpoints.find(key); it != spec.checkpoints.end()) {
    file = it->second;
  } else {
    throw TableError(what + ": " + path + ".checkpoint: no checkpoint for '" + key +
                     "' in \"checkpoints\"");
  }
  planner["checkpoint"] = file;
  planner["checkpoint_key"] = key;
  if (overrides.num_samples > 0) planner["num_samples"] = overrides.num_samples;
  if (overrides.stride > 0) planner["stride"] = overrides.stride;
  // Only when not the default, as SagePlannerConfig's JSON: default runs keep their cells' keys.
  if (!overrides.sampler.empty() && overrides.sampler != "spec") {
    planner["sampler"] = overrides.sampler;
  }
  if (!overrides.precision.empty() && overrides.precision != "float32") {
    planner["precision"] = overrides.precision;
  }
  if (overrides.guidance_autograd) planner["guidance_autograd"] = true;
  // Validate every SAGE option now rather than in the middle of a run.
  json sage_options = planner;
  sage_options.erase("name");
  sage_options.erase("checkpoint_key");
  try {
    SagePlannerConfigFromJson(sage_options, what);
  } catch (const std::exception& e) {
    throw TableError(std::string(e.what()) + " (in " + path + ")");
  }
  return planner;
}

// The plot's kind and the columns it names, checked before any cell runs.
void ValidatePlot(const TableSpec& spec) {
  if (spec.plot.is_null()) return;
  const std::string& what = spec.source_path;
  const std::string kind = spec.plot["kind"];
  auto is_metric = [&](const std::string& name) {
    for (const TableColumn& c : spec.columns) {
      if (c.name == name) return true;
    }
    return false;
  };
  auto is_label = [&](const std::string& name) {
    for (const std::string& l : spec.label_columns) {
      if (l == name) return true;
    }
    return false;
  };
  auto check = [&](const std::string& key, bool label, bool list) {
    if (!spec.plot.contains(key)) throw TableError(what + ": plot." + key + ": missing");
    const json& v = spec.plot[key];
    const json items = list ? v : json::array({v});
    if (list && !v.is_array()) throw TableError(what + ": plot." + key + ": must be a list");
    for (const json& item : items) {
      if (!item.is_string() || (label ? !is_label(item) : !is_metric(item))) {
        throw TableError(what + ": plot." + key + ": '" + item.dump() + "' is not a " +
                         (label ? "label" : "metric") + " column of the table");
      }
    }
  };
  if (kind == "lambda_curves") {
    check("x", true, false);
    check("left", false, true);
    check("right", false, true);
  } else if (kind == "relative_improvement_bars") {
    check("group", true, false);
    check("pair", true, false);
    check("metrics", false, true);
    if (spec.plot.contains("higher_is_better")) check("higher_is_better", false, true);
    for (const char* key : {"baseline", "treated"}) {
      if (!spec.plot.contains(key) || !spec.plot[key].is_string()) {
        throw TableError(what + ": plot." + key + ": must be a string");
      }
    }
  } else {
    throw TableError(what + ": plot.kind: unknown '" + kind +
                     "' (lambda_curves, relative_improvement_bars)");
  }
}

}  // namespace

const std::vector<std::string>& TableNames() {
  static const std::vector<std::string> names = {
      "main",         "eth_per_scene", "sdd_diagnostics",  "sdd_roles",      "lambda_sweep",
      "scalability",  "r2r_ablation",  "encoder_ablation", "two_stage",      "w_goal_sweep",
      "pseudo_roles", "social_force",  "sdd_multi_robot",  "socialgym_scale"};
  return names;
}

TableSpec ParseTableSpec(const json& root, const std::string& what,
                         const TableOverrides& overrides) {
  if (!root.is_object()) throw TableError(what + ": the table definition must be a JSON object");
  TableSpec spec;
  spec.source_path = what;
  JsonFields f(root, what, "");
  f.String("name", spec.name, true);
  f.String("title", spec.title, true);
  f.String("paper_table", spec.paper_table);
  f.String("note", spec.note);
  f.String("aggregate_note", spec.aggregate_note);
  f.Int("subset", spec.subset, 0, 1 << 30);
  if (overrides.subset > 0) spec.subset = overrides.subset;
  f.Accept("comment");

  for (const json& c : f.Array("label_columns", true)) {
    if (!c.is_string()) throw TableError(what + ": label_columns: every entry must be a string");
    spec.label_columns.push_back(c);
  }
  for (const json& c : f.Array("columns", true)) {
    if (c.is_string()) {
      spec.columns.push_back({c, c});
    } else if (c.is_object() && c.contains("name") && c["name"].is_string() &&
               c.contains("metric") && c["metric"].is_string() && c.size() == 2) {
      spec.columns.push_back({c["name"], c["metric"]});
    } else {
      throw TableError(what + ": columns: each is a name or {\"name\", \"metric\"}");
    }
  }
  if (spec.columns.empty()) throw TableError(what + ": columns: empty");
  if (const json& cps = f.Object("checkpoints"); !cps.is_null()) {
    for (const auto& item : cps.items()) {
      if (!item.value().is_string()) {
        throw TableError(what + ": checkpoints." + item.key() + ": must be a path string");
      }
      spec.checkpoints[item.key()] = item.value();
    }
  }
  // The command line's checkpoints replace the table's, here as in every cell, so that the
  // outputs' provenance names the files that were used.
  for (const auto& [key, file] : overrides.checkpoints) spec.checkpoints[key] = file;
  if (!overrides.every_checkpoint.empty()) {
    for (auto& [key, file] : spec.checkpoints) file = overrides.every_checkpoint;
  }
  if (root.contains("plot")) {
    spec.plot = root["plot"];
    f.Accept("plot");
    if (!spec.plot.is_object() || !spec.plot.contains("kind") || !spec.plot["kind"].is_string()) {
      throw TableError(what + ": plot: must be an object with a \"kind\"");
    }
  }
  json default_planner = json::object(), default_data = json::object();
  if (const json& d = f.Object("defaults"); !d.is_null()) {
    for (const auto& item : d.items()) {
      if (item.key() == "planner") {
        default_planner = item.value();
      } else if (item.key() == "data") {
        default_data = item.value();
      } else {
        throw TableError(what + ": defaults." + item.key() + ": unknown field (planner, data)");
      }
    }
  }
  std::set<std::string> ids;
  const json& rows = f.Array("rows", true);
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string path = "rows[" + std::to_string(r) + "]";
    JsonFields rf(rows[r], what, path);
    TableRow row;
    rf.String("id", row.id, true);
    rf.Bool("quoted", row.quoted);
    rf.String("metric_prefix", row.metric_prefix);
    if (!ids.insert(row.id).second)
      throw TableError(what + ": " + path + ".id: '" + row.id + "' appears twice");
    const json& labels = rf.Object("labels", true);
    for (const std::string& column : spec.label_columns) {
      if (!labels.contains(column) || !labels[column].is_string()) {
        throw TableError(what + ": " + path + ".labels." + column + ": missing (a string)");
      }
      row.labels[column] = labels[column];
    }
    if (labels.size() != spec.label_columns.size()) {
      throw TableError(what + ": " + path + ".labels: has a label that is not a label column");
    }
    json planner = default_planner;
    if (const json& p = rf.Object("planner"); !p.is_null()) planner.merge_patch(p);
    const json& parts = row.quoted ? json::array() : rf.Array("parts", true);
    if (row.quoted) rf.Accept("parts");
    if (!row.quoted && parts.empty()) throw TableError(what + ": " + path + ".parts: empty");
    for (size_t p = 0; p < parts.size(); ++p) {
      const std::string part_path = path + ".parts[" + std::to_string(p) + "]";
      if (!parts[p].is_object()) throw TableError(what + ": " + part_path + ": must be an object");
      json data = default_data;
      data.merge_patch(parts[p]);
      uint64_t seed = 1;
      if (data.contains("seed")) {
        if (!data["seed"].is_number_unsigned()) {
          throw TableError(what + ": " + part_path + ".seed: must be an unsigned integer");
        }
        seed = data["seed"];
        data.erase("seed");
      }
      int subset = spec.subset;
      if (data.contains("subset")) {
        if (!data["subset"].is_number_integer() || data["subset"].get<int>() < 0) {
          throw TableError(what + ": " + part_path + ".subset: must be an integer >= 0");
        }
        subset = data["subset"];
        data.erase("subset");
      }
      if (overrides.subset > 0) subset = overrides.subset;
      json cell = {
          {"data", ResolveData(data, what, part_path)}, {"subset", subset}, {"seed", seed}};
      cell["planner"] =
          ResolvePlanner(planner, cell["data"], spec, overrides, what, path + ".planner");
      row.parts.push_back(std::move(cell));
    }
    rf.Accept("planner");
    rf.RejectUnknown();
    spec.rows.push_back(std::move(row));
  }
  f.RejectUnknown();
  ValidatePlot(spec);
  return spec;
}

nlohmann::json ReadTableJson(const std::string& path, const std::string& what) {
  // The common reader: duplicate keys and non-finite numbers are refused (json::parse kept the
  // last of two "subset" keys).
  return ReadAs<TableError>([&] {
    try {
      return ReadJsonFile(path);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (the " + what + ")");
    }
  });
}

TableSpec LoadTableSpec(const std::string& path, const TableOverrides& overrides) {
  return ParseTableSpec(ReadTableJson(path, "table definition"), path, overrides);
}

std::string CellKey(const json& cell_config) {
  return "c" + Sha256Hex(cell_config.dump()).substr(0, 16);
}

DatasetSpec TablePartDataset(const json& data) {
  DatasetSpec dataset = ParseDatasetSource(data["dataset"].get<std::string>());
  dataset.roles = *ParsePseudoRoleStrategy(data["pseudo_roles"].get<std::string>());
  dataset.num_robots = data["num_robots"];
  return dataset;
}

void PinTableInputs(TableSpec& spec, const std::string& data_root) {
  std::map<std::string, std::string> data_hashes, checkpoint_hashes;  // each input hashed once
  for (TableRow& row : spec.rows) {
    for (json& part : row.parts) {
      json& data = part["data"];
      if (data.value("source", "") == "dataset") {
        const DatasetSpec dataset = TablePartDataset(data);
        const std::string id = data.dump();
        auto it = data_hashes.find(id);
        if (it == data_hashes.end()) {
          try {
            it = data_hashes.emplace(id, DatasetCacheKey(dataset, data_root)).first;
          } catch (const std::exception& e) {
            throw TableError(spec.source_path + ": row '" + row.id + "': " + e.what());
          }
        }
        data["files_sha256"] = it->second;
      }
      json& planner = part["planner"];
      if (planner.value("name", "") == "sage") {
        const std::string file = planner["checkpoint"];
        auto it = checkpoint_hashes.find(file);
        if (it == checkpoint_hashes.end()) {
          try {
            CheckInputFile(file, kMaxDataInputBytes);
            it = checkpoint_hashes.emplace(file, Sha256File(file)).first;
          } catch (const std::exception& e) {
            throw TableError(spec.source_path + ": row '" + row.id + "': checkpoint: " + e.what());
          }
        }
        planner["checkpoint_sha256"] = it->second;
      }
    }
  }
}

std::vector<TableCell> TableCells(const TableSpec& spec) {
  std::vector<TableCell> cells;
  std::set<std::string> keys;
  for (const TableRow& row : spec.rows) {
    for (const json& part : row.parts) {
      std::string key = CellKey(part);
      if (keys.insert(key).second) cells.push_back({std::move(key), part});
    }
  }
  return cells;
}

}  // namespace sage
