#include "experiments/lib/embodied_suite.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/git_revision.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_document.h"
#include "common/json_reader.h"
#include "common/split_mix64.h"
#include "harness/episode_log.h"
#include "harness/robot_metrics_json.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_reader.h"
#include "sage_core/model/gemm_precision.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/sim/episode_generator.h"
#include "sage_core/sim/sdd_replay_scenario.h"
#include "world/scenario_routes.h"
#include "world/time_limit.h"

namespace sage {
namespace {

using Json = nlohmann::json;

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

// The harness's robot metrics (robot_metrics_json.h) with every sentinel or non-finite number,
// and the time to goal of a robot that did not arrive, as null.
Json RobotJson(const RobotMetrics& m) {
  Json j = Json::parse(RobotMetricsJson(m).dump());
  std::function<void(Json&)> nulls = [&](Json& x) {
    if (x.is_number_float()) {
      x = FiniteOrNull(x.get<double>());
    } else if (x.is_structured()) {
      for (Json& child : x) nulls(child);
    }
  };
  nulls(j);
  if (!m.reached) j["time_to_goal"] = nullptr;
  return j;
}

// Episode-level values: means over robots, except minima and maxima over robots.
Json EpisodeJson(const EpisodeResult& r) {
  std::map<std::string, std::vector<double>> v;
  double min_entity = 1e9, min_robot = 1e9, max_slip = 0.0, max_yaw = 0.0, max_track = 0.0;
  for (const RobotMetrics& m : r.robots) {
    v["success"].push_back(m.success() ? 1.0 : 0.0);
    v["collision"].push_back(m.outcome == EpisodeOutcome::kCollision ? 1.0 : 0.0);
    v["timeout"].push_back(m.outcome == EpisodeOutcome::kTimeout ? 1.0 : 0.0);
    v["stuck"].push_back(m.stuck ? 1.0 : 0.0);
    v["at_fault"].push_back(m.at_fault());
    v["at_fault_entity"].push_back(m.at_fault_entity);
    v["at_fault_robot"].push_back(m.at_fault_robot);
    v["at_fault_wall"].push_back(m.at_fault_wall);
    v["hit_by"].push_back(m.hit_by);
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
    v["monitor_slowed_time"].push_back(m.monitor_slowed_time);
    v["monitor_wall_time"].push_back(m.monitor_wall_time);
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
  // Robots as trials, for the outcome shares' intervals over a group of episodes.
  int success = 0, collision = 0, timeout = 0, stuck = 0;
  for (const RobotMetrics& m : r.robots) {
    success += m.success();
    collision += m.outcome == EpisodeOutcome::kCollision;
    timeout += m.outcome == EpisodeOutcome::kTimeout;
    stuck += m.stuck;
  }
  j["outcome_counts"] = {{"robots", r.robots.size()},
                         {"success", success},
                         {"collision", collision},
                         {"timeout", timeout},
                         {"stuck", stuck}};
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
    names.push_back(kSageOpenLoop);
    return names;
  }();
  return kNames;
}

EmbodiedPlannerEntry ResolveEmbodiedPlanner(const std::string& name) {
  if (name == kSageOpenLoop) return {"sage", true};
  return {name, false};
}

bool IsSagePlanner(const std::string& name) { return name.rfind("sage", 0) == 0; }

namespace {

std::vector<int> ToInts(const std::vector<int64_t>& values) {
  return std::vector<int>(values.begin(), values.end());
}

CollisionMonitorConfig ReadCollisionMonitor(const Json& json, const std::string& source,
                                            const std::string& path) {
  JsonFields f(json, source, path);
  CollisionMonitorConfig monitor;
  f.Double("horizon", monitor.horizon, 0.1, 10.0);
  f.Double("step", monitor.step, 0.01, 1.0);
  f.Double("margin", monitor.margin, 0.0, 2.0);
  f.Bool("predict_bodies", monitor.predict_bodies);
  f.Double("creep_speed", monitor.creep_speed, 0.0, 0.1);
  f.RejectUnknown();
  if (monitor.step > monitor.horizon) f.Fail("step", "must not exceed the horizon");
  return monitor;
}

CrowdBehaviourMix ReadCrowd(const Json& json, const std::string& source, const std::string& path) {
  JsonFields f(json, source, path);
  CrowdBehaviourMix mix;
  std::string routes(EntityRouteModeName(mix.routes));
  f.String("routes", routes);
  const std::optional<EntityRouteMode> mode = ParseEntityRouteMode(routes);
  if (!mode) f.Fail("routes", "unknown '" + routes + "' (expected loop or once)");
  mix.routes = *mode;
  f.Double("invisible_share", mix.invisible_share, 0.0, 1.0);
  f.Double("distracted_share", mix.distracted_share, 0.0, 1.0);
  f.Double("hurried_share", mix.hurried_share, 0.0, 1.0);
  f.RejectUnknown();
  try {
    mix.Validate();
  } catch (const std::invalid_argument&) {
    f.Fail("invisible_share", "the three shares must sum to at most 1");
  }
  return mix;
}

Json CrowdJson(const CrowdBehaviourMix& mix) {
  return {{"routes", std::string(EntityRouteModeName(mix.routes))},
          {"invisible_share", mix.invisible_share},
          {"distracted_share", mix.distracted_share},
          {"hurried_share", mix.hurried_share}};
}

EmbodiedSuiteConfig ReadSuite(const Json& root, const std::string& source) {
  JsonFields f(root, source, "");
  const JsonReader& r = f.reader();
  std::string schema;
  f.String("schema", schema, true);
  if (schema != "sage-embodied/1") {
    f.Fail("schema", "unsupported schema '" + schema + "' (expected 'sage-embodied/1')");
  }
  EmbodiedSuiteConfig c;
  f.String("name", c.name, true);
  if (c.name.empty()) f.Fail("name", "must not be empty");
  f.Accept("description");
  c.planners = r.StringSet(f.Array("planners", true), "planners", EmbodiedPlannerNames());
  c.scene_sets = r.StringSet(f.Array("scene_sets", true), "scene_sets", SceneSetNames());
  c.robots = ToInts(r.IntegerSet(f.Array("robots", true), "robots", 1, 64));
  c.seeds = ToInts(r.IntegerSet(f.Array("seeds", true), "seeds", 0, 1 << 30));
  f.Double("duration", c.duration, 0.4, 600.0);
  f.Int("entities", c.entities, 0, 200);
  int64_t generator_seed = 0;
  f.Int64("generator_seed", generator_seed, 0, 1 << 30);
  c.generator_seed = static_cast<uint64_t>(generator_seed);
  if (const Json& crowd = f.Object("crowd"); !crowd.is_null()) {
    c.crowd = ReadCrowd(crowd, source, "crowd");
  }
  f.Double("deadline", c.deadline, 1e-3, 60.0);
  if (const Json& monitor = f.Object("collision_monitor"); !monitor.is_null()) {
    c.collision_monitor = ReadCollisionMonitor(monitor, source, "collision_monitor");
  }
  if (const Json& sage = f.Object("sage"); !sage.is_null()) {
    JsonFields s(sage, source, "sage");
    s.Int("samples", c.samples, 1, 256);
    s.Int("stride", c.stride, 1, 1000);
    s.Double("lambda", c.lambda, 0.0, 100.0);
    s.String("selection", c.selection);
    if (const std::string problem = SelectionRuleProblem(c.selection); !problem.empty()) {
      s.Fail("selection", problem);
    }
    s.Double("consistency_weight", c.consistency_weight, 0.0, 1e6);
    s.Double("progress_weight", c.progress_weight, 0.0, 1e6);
    s.Double("stall_progress_weight", c.stall_progress_weight, 0.0, 1e6);
    s.Bool("passage_give_way", c.passage_give_way);
    s.Double("safety_margin", c.safety_margin, -10.0, 10.0);
    s.String("precision", c.precision);
    if (const std::string problem = GemmPrecisionProblem(c.precision); !problem.empty()) {
      s.Fail("precision", problem);
    }
    s.String("frame", c.frame);
    if (const std::string problem = FrameProblem(c.frame); !problem.empty()) {
      s.Fail("frame", problem);
    }
    s.String("arrival", c.arrival);
    if (const std::string problem = ArrivalProblem(c.arrival); !problem.empty()) {
      s.Fail("arrival", problem);
    }
    s.RejectUnknown();
  }
  const bool wants_sdd =
      std::find(c.scene_sets.begin(), c.scene_sets.end(), "sdd") != c.scene_sets.end();
  if (const Json& sdd = f.Object("sdd"); !sdd.is_null()) {
    JsonFields s(sdd, source, "sdd");
    c.sdd_files = r.StringSet(s.Array("files", true), "sdd.files", {});
    s.Double("duration", c.sdd_duration, 0.4, 600.0);
    s.Int("max_entities", c.sdd_max_entities, 0, 200);
    s.RejectUnknown();
    for (size_t i = 0; i < c.sdd_files.size(); ++i) {
      const std::string& file = c.sdd_files[i];
      if (file.rfind("sdd/from_raw/", 0) != 0 || file.find("..") != std::string::npos) {
        r.Fail(JsonElement("sdd.files", i),
               "expected a path under sdd/from_raw/ (the exact 2.5 fps protocol)");
      }
    }
  } else if (wants_sdd) {
    f.Fail("sdd", "missing (scene_sets has \"sdd\")");
  }
  f.RejectUnknown();
  return c;
}

}  // namespace

EmbodiedSuiteConfig ParseEmbodiedSuiteConfig(const std::string& json_text,
                                             const std::string& source) {
  return ReadAs<EmbodiedConfigError>(
      [&] { return ReadSuite(ParseJsonDocument(json_text, source), source); });
}

EmbodiedSuiteConfig LoadEmbodiedSuiteConfig(const std::string& path) {
  return ParseEmbodiedSuiteConfig(ReadAs<EmbodiedConfigError>([&] { return ReadInputFile(path); }),
                                  path);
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
          EmbodiedCell cell;
          cell.planner = planner;
          cell.scene_set = set;
          cell.n_robots = n;
          cell.seed = seed;
          cell.deadline = config.deadline;
          cell.collision_monitor = config.collision_monitor;
          if (set == "sdd") {
            cell.duration = config.sdd_duration;
            cell.sdd_file = config.sdd_files[seed % config.sdd_files.size()];
            cell.max_entities = config.sdd_max_entities;
          } else {
            cell.duration = config.duration;
            cell.entities = config.entities;
            cell.generator_seed = config.generator_seed;
            cell.crowd = config.crowd;
          }
          if (IsSagePlanner(planner)) {
            cell.samples = config.samples;
            cell.stride = config.stride;
            cell.lambda = config.lambda;
            cell.selection = config.selection;
            cell.consistency_weight = config.consistency_weight;
            cell.progress_weight = config.progress_weight;
            cell.stall_progress_weight = config.stall_progress_weight;
            cell.passage_give_way = config.passage_give_way;
            cell.safety_margin = config.safety_margin;
            cell.precision = config.precision;
            cell.frame = config.frame;
            cell.arrival = config.arrival;
            cell.checkpoint_sha256 = checkpoint_sha256;
          }
          cells.push_back({CellKey(planner, set, n, seed), EmbodiedCellJson(cell)});
        }
      }
    }
  }
  return cells;
}

Json EmbodiedCellJson(const EmbodiedCell& cell) {
  Json j;
  j["planner"] = cell.planner;
  j["scene_set"] = cell.scene_set;
  j["n_robots"] = cell.n_robots;
  j["seed"] = cell.seed;
  j["deadline"] = cell.deadline;
  j["duration"] = cell.duration;
  // Only when set, so that cells of suites without it keep their configs (and keys' results).
  if (cell.collision_monitor)
    j["collision_monitor"] = CollisionMonitorJson(*cell.collision_monitor);
  if (cell.scene_set == "sdd") {
    j["sdd_file"] = cell.sdd_file;
    j["max_entities"] = cell.max_entities;
  } else {
    j["entities"] = cell.entities;
    j["generator_seed"] = cell.generator_seed;
    // Only when set, so that cells of suites without it keep their configs (and keys' results).
    if (!cell.crowd.IsDefault()) j["crowd"] = CrowdJson(cell.crowd);
  }
  if (IsSagePlanner(cell.planner)) {
    j["samples"] = cell.samples;
    j["stride"] = cell.stride;
    j["lambda"] = cell.lambda;
    if (cell.selection != "lowest_energy") {
      j["selection"] = cell.selection;
      j["consistency_weight"] = cell.consistency_weight;
      if (SelectionUsesProgressWeight(cell.selection)) j["progress_weight"] = cell.progress_weight;
      if (SelectionUsesSafetyMargin(cell.selection)) j["safety_margin"] = cell.safety_margin;
    }
    if (cell.precision != "float32") j["precision"] = cell.precision;
    if (cell.frame != "world") j["frame"] = cell.frame;
    if (cell.arrival != "model") j["arrival"] = cell.arrival;
    if (cell.stall_progress_weight > 0.0) j["stall_progress_weight"] = cell.stall_progress_weight;
    if (cell.passage_give_way) j["passage_give_way"] = true;
    j["checkpoint_sha256"] = cell.checkpoint_sha256;
  }
  return j;
}

EmbodiedCell EmbodiedCellFromJson(const Json& json, const std::string& source) {
  return ReadAs<EmbodiedConfigError>([&] {
    JsonFields f(json, source, "");
    EmbodiedCell cell;
    f.String("planner", cell.planner, true);
    f.String("scene_set", cell.scene_set, true);
    f.Int("n_robots", cell.n_robots, 1, 64, true);
    f.Int("seed", cell.seed, 0, 1 << 30, true);
    f.Double("deadline", cell.deadline, 1e-3, 60.0, true);
    f.Double("duration", cell.duration, 0.4, 600.0, true);
    if (const Json& monitor = f.Object("collision_monitor"); !monitor.is_null()) {
      cell.collision_monitor = ReadCollisionMonitor(monitor, source, "collision_monitor");
    }
    const bool sdd = cell.scene_set == "sdd";
    if (sdd) {
      f.String("sdd_file", cell.sdd_file, true);
      f.Int("max_entities", cell.max_entities, 0, 200, true);
    } else {
      f.Int("entities", cell.entities, 0, 200, true);
      f.UInt64("generator_seed", cell.generator_seed, true);
      if (const Json& crowd = f.Object("crowd"); !crowd.is_null()) {
        cell.crowd = ReadCrowd(crowd, source, "crowd");
      }
    }
    if (IsSagePlanner(cell.planner)) {
      f.Int("samples", cell.samples, 1, 256, true);
      f.Int("stride", cell.stride, 1, 1000, true);
      f.Double("lambda", cell.lambda, 0.0, 100.0, true);
      f.String("selection", cell.selection);
      if (const std::string problem = SelectionRuleProblem(cell.selection); !problem.empty()) {
        f.Fail("selection", problem);
      }
      f.Double("consistency_weight", cell.consistency_weight, 0.0, 1e6);
      f.Double("progress_weight", cell.progress_weight, 0.0, 1e6);
      f.Double("stall_progress_weight", cell.stall_progress_weight, 0.0, 1e6);
      f.Bool("passage_give_way", cell.passage_give_way);
      f.Double("safety_margin", cell.safety_margin, -10.0, 10.0);
      f.String("precision", cell.precision);
      if (const std::string problem = GemmPrecisionProblem(cell.precision); !problem.empty()) {
        f.Fail("precision", problem);
      }
      f.String("frame", cell.frame);
      if (const std::string problem = FrameProblem(cell.frame); !problem.empty()) {
        f.Fail("frame", problem);
      }
      f.String("arrival", cell.arrival);
      if (const std::string problem = ArrivalProblem(cell.arrival); !problem.empty()) {
        f.Fail("arrival", problem);
      }
      f.String("checkpoint_sha256", cell.checkpoint_sha256, true);
    }
    f.RejectUnknown();
    return cell;
  });
}

Scenario EmbodiedCellScenario(const EmbodiedCell& cell, const std::string& data_root) {
  if (cell.scene_set == "sdd") {
    const std::string path = data_root + "/" + cell.sdd_file;
    const SddBoxSizes boxes = SddBoxSizes::Load(data_root + "/sdd/from_raw/track_box_sizes.csv");
    const Recording recording = LoadSddRecording(path, cell.sdd_file, SddProtocol::kRaw, boxes);
    SddReplayOptions options;
    options.num_robots = cell.n_robots;
    options.seed = static_cast<uint64_t>(cell.seed);
    options.duration = cell.duration;
    options.max_entities = cell.max_entities;
    return SddReplayScenario(recording, options);
  }
  EpisodeGeneratorConfig generator;
  generator.set = cell.scene_set == "controlled" ? EpisodeSet::kControlled : EpisodeSet::kSocialGym;
  generator.split = EpisodeSplit::kTest;
  generator.seed = cell.generator_seed;
  generator.min_robots = generator.max_robots = cell.n_robots;
  generator.entities = cell.entities;
  Scenario scenario = EpisodeGenerator(generator).Generate(static_cast<uint64_t>(cell.seed));
  ApplyCrowdBehaviourMix(cell.crowd, SplitMix64(scenario.seed ^ 0x63726f7764ULL), scenario);
  // The episode protocol sets each robot's time limit from its route; the cell's duration caps
  // the episode, which lasts no longer than its slowest robot's limit.
  double longest = 0.0;
  for (const Route& route : ScenarioRoutes(scenario, MakeLayout(scenario.layout))) {
    longest = std::max(
        longest, UncappedRobotTimeLimit(scenario.time_limit, route.Length(), kRouteCruiseSpeed));
  }
  scenario.duration = std::min(cell.duration, longest);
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
  j["git_revision"] = GitRevision();
  return j;
}

Json RunEmbodiedCell(const TableCell& cell, const EmbodiedRunContext& context) {
  const EmbodiedCell c = EmbodiedCellFromJson(cell.config, "cell " + cell.key);
  const EmbodiedPlannerEntry entry = ResolveEmbodiedPlanner(c.planner);
  PlannerOptions options;
  options.sage.checkpoint = context.checkpoint;
  if (IsSagePlanner(c.planner)) {
    options.sage.num_samples = c.samples;
    options.sage.stride = c.stride;
    options.sage.guidance.lambda = c.lambda;
    options.sage.selection = c.selection;
    options.sage.consistency_weight = c.consistency_weight;
    options.sage.progress_weight = c.progress_weight;
    options.sage.stall_progress_weight = c.stall_progress_weight;
    options.sage.passage_give_way = c.passage_give_way;
    options.sage.safety_margin = c.safety_margin;
    options.sage.precision = ParseGemmPrecision(c.precision, "cell " + cell.key);
    options.sage.frame = c.frame;
    options.sage.arrival = c.arrival;
  }
  Scenario scenario;
  try {
    scenario = EmbodiedCellScenario(c, context.data_root);
  } catch (const std::exception& e) {
    // A scene the generator or the data cannot give (N_r robots do not fit, no SDD window):
    // the cell is a failed episode with the reason, and the suite goes on.
    return {{"status", "failed"},
            {"failure", std::string("scene: ") + e.what()},
            {"git_revision", GitRevision()}};
  }
  std::unique_ptr<Planner> planner = context.make_planner
                                         ? context.make_planner(entry.planner, options)
                                         : MakePlanner(entry.planner, options);
  EpisodeConfig config;
  config.duration = scenario.duration;
  config.seed = scenario.seed;
  config.open_loop = entry.open_loop;
  config.entity_mode =
      c.scene_set == "sdd" ? EntityMotionMode::kReplay : EntityMotionMode::kSocialForce;
  config.deadline = c.deadline;
  config.collision_monitor = c.collision_monitor;
  config.log_entities = false;
  config.provenance["cell"] = cell.key;
  if (!context.checkpoint.empty() && IsSagePlanner(c.planner)) {
    config.provenance["checkpoint"] = context.checkpoint;
    config.provenance["checkpoint_sha256"] = c.checkpoint_sha256;
  }
  const std::string out_dir = context.episodes_dir + "/" + cell.key;
  std::filesystem::create_directories(out_dir);
  SaveScenario(scenario, out_dir + "/scenario.json");
  const EpisodeResult result = RunEpisode(scenario, *planner, config, out_dir);
  return EpisodeResultJson(result, scenario);
}

}  // namespace sage
