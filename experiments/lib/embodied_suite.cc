#include "experiments/lib/embodied_suite.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "experiments/lib/sdd_replay_scenario.h"
#include "experiments/lib/tracking_error_hook.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_reader.h"
#include "sage_core/sim/episode_generator.h"

namespace sage {
namespace {

using Json = nlohmann::json;

[[noreturn]] void Fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw EmbodiedConfigError(source + ": " + field + ": " + what);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  void CheckKeys(const Json& object, const std::string& path,
                 const std::set<std::string>& allowed) const {
    if (!object.is_object())
      Fail(source_, path.empty() ? "(top level)" : path, "expected an object");
    for (const auto& item : object.items()) {
      if (!allowed.count(item.key())) Fail(source_, Join(path, item.key()), "unknown field");
    }
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  double Number(const Json& object, const std::string& path, const std::string& key,
                double fallback, double min, double max) const {
    if (!object.contains(key)) return fallback;
    const Json& v = object.at(key);
    if (!v.is_number()) Fail(source_, Join(path, key), "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < min || x > max) {
      std::ostringstream s;
      s << x << " is outside [" << min << ", " << max << "]";
      Fail(source_, Join(path, key), s.str());
    }
    return x;
  }
  int Integer(const Json& object, const std::string& path, const std::string& key, int fallback,
              int min, int max) const {
    if (!object.contains(key)) return fallback;
    const Json& v = object.at(key);
    if (!v.is_number_integer()) Fail(source_, Join(path, key), "expected an integer");
    const long long x = v.get<long long>();
    if (x < min || x > max) {
      Fail(source_, Join(path, key),
           std::to_string(x) + " is outside [" + std::to_string(min) + ", " + std::to_string(max) +
               "]");
    }
    return static_cast<int>(x);
  }
  std::string String(const Json& object, const std::string& path, const std::string& key) const {
    if (!object.contains(key)) Fail(source_, Join(path, key), "missing");
    const Json& v = object.at(key);
    if (!v.is_string() || v.get<std::string>().empty()) {
      Fail(source_, Join(path, key), "expected a non-empty string");
    }
    return v.get<std::string>();
  }
  std::vector<std::string> Strings(const Json& object, const std::string& path,
                                   const std::string& key,
                                   const std::vector<std::string>& allowed) const {
    const std::string field = Join(path, key);
    if (!object.contains(key)) Fail(source_, field, "missing");
    const Json& v = object.at(key);
    if (!v.is_array() || v.empty()) Fail(source_, field, "expected a non-empty array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string element = field + "[" + std::to_string(i) + "]";
      if (!v[i].is_string()) Fail(source_, element, "expected a string");
      const std::string s = v[i].get<std::string>();
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(source_, element, "unknown '" + s + "' (expected one of " + list + ")");
      }
      if (std::find(out.begin(), out.end(), s) != out.end()) Fail(source_, element, "duplicate");
      out.push_back(s);
    }
    return out;
  }
  std::vector<int> Integers(const Json& object, const std::string& key, int min, int max) const {
    if (!object.contains(key)) Fail(source_, key, "missing");
    const Json& v = object.at(key);
    if (!v.is_array() || v.empty()) Fail(source_, key, "expected a non-empty array of integers");
    std::vector<int> out;
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string element = key + "[" + std::to_string(i) + "]";
      if (!v[i].is_number_integer()) Fail(source_, element, "expected an integer");
      const long long x = v[i].get<long long>();
      if (x < min || x > max) {
        Fail(source_, element,
             std::to_string(x) + " is outside [" + std::to_string(min) + ", " +
                 std::to_string(max) + "]");
      }
      if (std::find(out.begin(), out.end(), static_cast<int>(x)) != out.end()) {
        Fail(source_, element, "duplicate");
      }
      out.push_back(static_cast<int>(x));
    }
    return out;
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

const std::vector<std::string>& SceneSetNames() {
  static const std::vector<std::string> kNames = {"controlled", "socialgym", "sdd"};
  return kNames;
}

// Non-finite or sentinel values become null so that the JSON holds only finite numbers.
Json FiniteOrNull(double x, double sentinel_at_or_above = 1e8) {
  if (!std::isfinite(x) || x >= sentinel_at_or_above) return nullptr;
  return x;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

Json RobotJson(const RobotMetrics& m) {
  Json j;
  j["reached"] = m.reached;
  j["success"] = m.success();
  j["time_to_goal"] = m.reached ? Json(m.time_to_goal) : Json(nullptr);
  j["final_goal_distance"] = m.final_goal_distance;
  j["path_length"] = m.path_length;
  j["shortest_path"] = m.shortest_path;
  j["spl"] = m.spl;
  j["mean_speed"] = m.mean_speed;
  j["max_speed"] = m.max_speed;
  j["mean_acceleration"] = m.mean_acceleration;
  j["max_acceleration"] = m.max_acceleration;
  j["rms_jerk"] = m.rms_jerk;
  j["stalled_time"] = m.stalled_time;
  j["speed_violation_rate"] = m.speed_violation_rate;
  j["lateral_violation_rate"] = m.lateral_violation_rate;
  j["yaw_rate_violation_rate"] = m.yaw_rate_violation_rate;
  j["max_lateral_slip"] = m.max_lateral_slip;
  j["max_yaw_rate"] = m.max_yaw_rate;
  j["margin_breach_rate"] = m.margin_breach_rate;
  j["svr"] = m.svr;
  j["pir"] = m.pir;
  j["interaction_pair_ticks"] = m.interaction_pair_ticks;
  j["zone_intimate"] = m.zone_share[0];
  j["zone_personal"] = m.zone_share[1];
  j["zone_social"] = m.zone_share[2];
  j["min_entity_distance"] = FiniteOrNull(m.min_entity_distance);
  j["min_entity_clearance"] = FiniteOrNull(m.min_entity_clearance);
  j["min_robot_distance"] = FiniteOrNull(m.min_robot_distance);
  j["min_wall_clearance"] = FiniteOrNull(m.min_wall_clearance);
  j["contacts_entity"] = m.contacts_entity;
  for (Role role : {Role::kPha, Role::kHnaa, Role::kSsaa}) {
    j["contacts_" + std::string(TraitsOf(role).name)] = m.contacts_entity_by_role[RoleId(role)];
  }
  j["contacts_robot"] = m.contacts_robot;
  j["contacts_wall"] = m.contacts_wall;
  j["mean_tracking_error"] = m.mean_tracking_error;
  j["max_tracking_error"] = m.max_tracking_error;
  j["tracking_samples"] = m.tracking_samples;
  j["planned_steps"] = m.planned_steps;
  j["plan_speed_violation_rate"] = m.plan_speed_violation_rate;
  j["plan_lateral_violation_rate"] = m.plan_lateral_violation_rate;
  j["plan_yaw_rate_violation_rate"] = m.plan_yaw_rate_violation_rate;
  return j;
}

// Episode-level values: means over robots, except minima and maxima over robots.
Json EpisodeJson(const EpisodeResult& r) {
  std::map<std::string, std::vector<double>> v;
  double min_entity = 1e9, min_robot = 1e9, max_slip = 0.0, max_yaw = 0.0, max_track = 0.0;
  for (const RobotMetrics& m : r.robots) {
    v["success"].push_back(m.success() ? 1.0 : 0.0);
    v["reached"].push_back(m.reached ? 1.0 : 0.0);
    if (m.reached) v["time_to_goal"].push_back(m.time_to_goal);
    v["contacts"].push_back(m.contacts_entity + m.contacts_robot + m.contacts_wall);
    v["contacts_entity"].push_back(m.contacts_entity);
    v["contacts_PHA"].push_back(m.contacts_entity_by_role[RoleId(Role::kPha)]);
    v["contacts_HNAA"].push_back(m.contacts_entity_by_role[RoleId(Role::kHnaa)]);
    v["contacts_SSAA"].push_back(m.contacts_entity_by_role[RoleId(Role::kSsaa)]);
    v["contacts_robot"].push_back(m.contacts_robot);
    v["contacts_wall"].push_back(m.contacts_wall);
    v["margin_breach_rate"].push_back(m.margin_breach_rate);
    v["svr"].push_back(m.svr);
    v["pir"].push_back(m.pir);
    v["zone_intimate"].push_back(m.zone_share[0]);
    v["zone_personal"].push_back(m.zone_share[1]);
    v["zone_social"].push_back(m.zone_share[2]);
    v["path_length"].push_back(m.path_length);
    v["spl"].push_back(m.spl);
    v["mean_speed"].push_back(m.mean_speed);
    v["mean_acceleration"].push_back(m.mean_acceleration);
    v["rms_jerk"].push_back(m.rms_jerk);
    v["stalled_time"].push_back(m.stalled_time);
    v["speed_violation_rate"].push_back(m.speed_violation_rate);
    v["lateral_violation_rate"].push_back(m.lateral_violation_rate);
    v["yaw_rate_violation_rate"].push_back(m.yaw_rate_violation_rate);
    v["plan_speed_violation_rate"].push_back(m.plan_speed_violation_rate);
    v["plan_lateral_violation_rate"].push_back(m.plan_lateral_violation_rate);
    v["plan_yaw_rate_violation_rate"].push_back(m.plan_yaw_rate_violation_rate);
    v["mean_tracking_error"].push_back(m.mean_tracking_error);
    min_entity = std::min(min_entity, m.min_entity_distance);
    min_robot = std::min(min_robot, m.min_robot_distance);
    max_slip = std::max(max_slip, m.max_lateral_slip);
    max_yaw = std::max(max_yaw, m.max_yaw_rate);
    max_track = std::max(max_track, m.max_tracking_error);
  }
  Json j = Json::object();
  for (const auto& [name, values] : v)
    j[name] = values.empty() ? Json(nullptr) : Json(Mean(values));
  if (!j.contains("time_to_goal")) j["time_to_goal"] = nullptr;
  j["min_entity_distance"] = FiniteOrNull(min_entity);
  j["min_robot_distance"] = FiniteOrNull(min_robot);
  j["max_lateral_slip"] = max_slip;
  j["max_yaw_rate"] = max_yaw;
  j["max_tracking_error"] = max_track;
  j["latency_mean_ms"] = r.planner.mean_ms;
  j["latency_p95_ms"] = r.planner.p95_ms;
  j["deadline_miss_rate"] =
      r.planner.calls > 0 ? static_cast<double>(r.planner.deadline_misses) / r.planner.calls : 0.0;
  return j;
}

std::string CellKey(const std::string& planner, const std::string& set, int n_robots, int seed) {
  return planner + "." + set + ".nr" + std::to_string(n_robots) + ".s" + std::to_string(seed);
}

}  // namespace

const std::vector<std::string>& EmbodiedPlannerNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names = PlannerNames();
    names.push_back("sage_open_loop");
    return names;
  }();
  return kNames;
}

bool IsSagePlanner(const std::string& name) { return name.rfind("sage", 0) == 0; }

EmbodiedSuiteConfig ParseEmbodiedSuiteConfig(const std::string& json_text,
                                             const std::string& source) {
  Json root;
  try {
    root = Json::parse(json_text);
  } catch (const Json::exception& e) {  // parse errors and number overflow (1e999)
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    Fail(source, "(top level)", "not valid JSON: " + what);
  }
  const Reader r(source);
  r.CheckKeys(root, "",
              {"schema", "name", "description", "planners", "scene_sets", "robots", "seeds",
               "duration", "entities", "generator_seed", "deadline", "sdd", "sage"});
  if (r.String(root, "", "schema") != "sage-embodied/1") {
    Fail(source, "schema", "expected \"sage-embodied/1\"");
  }
  EmbodiedSuiteConfig c;
  c.name = r.String(root, "", "name");
  c.planners = r.Strings(root, "", "planners", EmbodiedPlannerNames());
  c.scene_sets = r.Strings(root, "", "scene_sets", SceneSetNames());
  c.robots = r.Integers(root, "robots", 1, 64);
  c.seeds = r.Integers(root, "seeds", 0, 1 << 30);
  c.duration = r.Number(root, "", "duration", c.duration, 0.4, 600.0);
  c.entities = r.Integer(root, "", "entities", c.entities, 0, 200);
  c.generator_seed = r.Integer(root, "", "generator_seed", 0, 0, 1 << 30);
  c.deadline = r.Number(root, "", "deadline", c.deadline, 1e-3, 60.0);
  if (root.contains("sage")) {
    const Json& s = root.at("sage");
    r.CheckKeys(s, "sage", {"samples", "stride", "lambda"});
    c.samples = r.Integer(s, "sage", "samples", c.samples, 1, 256);
    c.stride = r.Integer(s, "sage", "stride", c.stride, 1, 1000);
    c.lambda = r.Number(s, "sage", "lambda", c.lambda, 0.0, 100.0);
  }
  const bool wants_sdd =
      std::find(c.scene_sets.begin(), c.scene_sets.end(), "sdd") != c.scene_sets.end();
  if (root.contains("sdd")) {
    const Json& s = root.at("sdd");
    r.CheckKeys(s, "sdd", {"files", "duration", "max_entities"});
    c.sdd_files = r.Strings(s, "sdd", "files", {});
    c.sdd_duration = r.Number(s, "sdd", "duration", c.sdd_duration, 0.4, 600.0);
    c.sdd_max_entities = r.Integer(s, "sdd", "max_entities", c.sdd_max_entities, 0, 200);
    for (size_t i = 0; i < c.sdd_files.size(); ++i) {
      const std::string& f = c.sdd_files[i];
      if (f.rfind("sdd/from_raw/", 0) != 0 || f.find("..") != std::string::npos) {
        Fail(source, "sdd.files[" + std::to_string(i) + "]",
             "expected a path under sdd/from_raw/ (the exact 2.5 fps protocol)");
      }
    }
  } else if (wants_sdd) {
    Fail(source, "sdd", "missing (scene_sets has \"sdd\")");
  }
  return c;
}

EmbodiedSuiteConfig LoadEmbodiedSuiteConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw EmbodiedConfigError(path + ": cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return ParseEmbodiedSuiteConfig(s.str(), path);
}

std::vector<TableCell> EmbodiedCells(const EmbodiedSuiteConfig& config,
                                     const std::string& checkpoint_sha256) {
  std::vector<TableCell> cells;
  for (const std::string& planner : config.planners) {
    if (IsSagePlanner(planner) && checkpoint_sha256.empty()) {
      throw EmbodiedConfigError("suite " + config.name + ": planner " + planner +
                                " needs --checkpoint");
    }
    for (const std::string& set : config.scene_sets) {
      for (int n : config.robots) {
        for (int seed : config.seeds) {
          Json j;
          j["planner"] = planner;
          j["scene_set"] = set;
          j["n_robots"] = n;
          j["seed"] = seed;
          j["deadline"] = config.deadline;
          if (set == "sdd") {
            j["duration"] = config.sdd_duration;
            j["sdd_file"] = config.sdd_files[seed % config.sdd_files.size()];
            j["max_entities"] = config.sdd_max_entities;
          } else {
            j["duration"] = config.duration;
            j["entities"] = config.entities;
            j["generator_seed"] = config.generator_seed;
          }
          if (IsSagePlanner(planner)) {
            j["samples"] = config.samples;
            j["stride"] = config.stride;
            j["lambda"] = config.lambda;
            j["checkpoint_sha256"] = checkpoint_sha256;
          }
          cells.push_back({CellKey(planner, set, n, seed), j});
        }
      }
    }
  }
  return cells;
}

Scenario EmbodiedCellScenario(const Json& cell, const std::string& data_root) {
  const std::string set = cell.at("scene_set");
  const int n_robots = cell.at("n_robots");
  const int seed = cell.at("seed");
  const double duration = cell.at("duration");
  if (set == "sdd") {
    const std::string file = cell.at("sdd_file");
    const std::string path = data_root + "/" + file;
    const SddBoxSizes boxes = SddBoxSizes::Load(data_root + "/sdd/from_raw/track_box_sizes.csv");
    const Recording recording = LoadSddRecording(path, file, SddProtocol::kRaw, boxes);
    SddReplayOptions options;
    options.num_robots = n_robots;
    options.seed = static_cast<uint64_t>(seed);
    options.duration = duration;
    options.max_entities = cell.at("max_entities");
    return SddReplayScenario(recording, options);
  }
  EpisodeGeneratorConfig generator;
  generator.set = set == "controlled" ? EpisodeSet::kControlled : EpisodeSet::kSocialGym;
  generator.split = EpisodeSplit::kTest;
  generator.seed = cell.at("generator_seed").get<uint64_t>();
  generator.min_robots = generator.max_robots = n_robots;
  generator.entities = cell.at("entities");
  Scenario scenario = EpisodeGenerator(generator).Generate(static_cast<uint64_t>(seed));
  scenario.duration = duration;
  return scenario;
}

Json EpisodeResultJson(const EpisodeResult& r, const Scenario& scenario) {
  Json j;
  j["status"] = r.failed ? "failed" : "completed";
  if (r.failed) j["failure"] = r.failure;
  j["scene"] = {{"name", scenario.name},
                {"layout", std::string(LayoutName(scenario.layout.type))},
                {"robots", scenario.robots.size()},
                {"entities", scenario.entities.size()},
                {"profile", scenario.profile.name}};
  j["sim_time"] = r.sim_time;
  j["physics_steps"] = r.physics_steps;
  j["wall_seconds"] = r.wall_seconds;
  j["planner_stats"] = {
      {"calls", r.planner.calls},   {"mean_ms", r.planner.mean_ms},
      {"p50_ms", r.planner.p50_ms}, {"p95_ms", r.planner.p95_ms},
      {"max_ms", r.planner.max_ms}, {"deadline_misses", r.planner.deadline_misses}};
  Json robots = Json::array();
  for (const RobotMetrics& m : r.robots) robots.push_back(RobotJson(m));
  j["robots"] = robots;
  j["episode"] = EpisodeJson(r);
  return j;
}

Json RunEmbodiedCell(const TableCell& cell, const EmbodiedRunContext& context) {
  const Json& c = cell.config;
  const std::string planner_name = c.at("planner");
  PlannerChoice choice;
  choice.name = planner_name == "sage_open_loop" ? "sage" : planner_name;
  choice.checkpoint = context.checkpoint;
  choice.threads = context.threads;
  if (IsSagePlanner(planner_name)) {
    choice.samples = c.at("samples");
    choice.stride = c.at("stride");
    choice.lambda = c.at("lambda");
  }
  Scenario scenario;
  try {
    scenario = EmbodiedCellScenario(c, context.data_root);
  } catch (const std::exception& e) {
    // A scene the generator or the data cannot give (N_r robots do not fit, no SDD window):
    // the cell is a failed episode with the reason, and the suite goes on.
    return {{"status", "failed"}, {"failure", std::string("scene: ") + e.what()}};
  }
  std::unique_ptr<Planner> planner =
      context.make_planner ? context.make_planner(choice) : MakePlanner(choice);
  EpisodeConfig config;
  config.duration = scenario.duration;
  config.seed = scenario.seed;
  config.open_loop = planner_name == "sage_open_loop";
  config.entity_mode =
      c.at("scene_set") == "sdd" ? EntityMotionMode::kReplay : EntityMotionMode::kSocialForce;
  config.deadline = c.at("deadline");
  config.log_entities = false;
  config.provenance["cell"] = cell.key;
  if (!context.checkpoint.empty() && IsSagePlanner(planner_name)) {
    config.provenance["checkpoint"] = context.checkpoint;
    config.provenance["checkpoint_sha256"] = c.at("checkpoint_sha256").get<std::string>();
  }
  const std::string out_dir = context.episodes_dir + "/" + cell.key;
  std::filesystem::create_directories(out_dir);
  SaveScenario(scenario, out_dir + "/scenario.json");
  TrackingErrorHook tracking(config.physics_dt * config.control_decimation);
  EpisodeResult result = RunEpisode(scenario, *planner, config, out_dir, &tracking);
  const std::vector<TrackingErrorStats> stats = tracking.Stats();
  for (size_t j = 0; j < result.robots.size() && j < stats.size(); ++j) {
    result.robots[j].mean_tracking_error = stats[j].mean;
    result.robots[j].max_tracking_error = stats[j].max;
    result.robots[j].tracking_samples = stats[j].samples;
  }
  return EpisodeResultJson(result, scenario);
}

}  // namespace sage
