#include "harness/episode_log.h"

#include <array>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/git_revision.h"
#include "common/number_format.h"
#include "controllers/robot_limits.h"
#include "harness/robot_metrics_json.h"
#include "world/scenario_routes.h"

namespace sage {
namespace {

using ordered_json = nlohmann::ordered_json;

std::string PathIn(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

ordered_json ToJson(const Eigen::Vector2d& v) { return ordered_json::array({v.x(), v.y()}); }

ordered_json ConfigJson(const EpisodeConfig& c, double duration, const Scenario& scenario) {
  ordered_json provenance = ordered_json::object();
  for (const auto& [k, v] : c.provenance) provenance[k] = v;
  const TrackerLimits limits = c.limits.value_or(RobotTrackerLimits(scenario));
  const auto optional_number = [](const std::optional<double>& v) {
    return v ? ordered_json(*v) : ordered_json(nullptr);
  };
  return {{"physics_hz", 1.0 / c.physics_dt},
          {"control_hz", 1.0 / (c.physics_dt * c.control_decimation)},
          {"replan_period", c.replan_period},
          {"duration", duration},
          {"entity_mode", std::string(EntityMotionModeName(c.entity_mode))},
          {"open_loop", c.open_loop},
          {"stop_when_done", c.stop_when_done},
          {"end_on_collision", c.end_on_collision},
          {"collision_monitor", c.collision_monitor
                                    ? ordered_json(CollisionMonitorJson(*c.collision_monitor))
                                    : ordered_json(nullptr)},
          {"time_limit",
           {{"factor", scenario.time_limit.factor},
            {"min_seconds", scenario.time_limit.min_seconds},
            {"cruise_speed", kRouteCruiseSpeed}}},
          {"deadline_s", c.deadline},
          {"tracker",
           {{"k_x", c.gains.k_x},
            {"k_y", c.gains.k_y},
            {"k_theta", c.gains.k_theta},
            {"v_max", limits.v_max},
            {"omega_max", limits.omega_max},
            {"linear_acceleration_max", optional_number(limits.linear_acceleration_max)},
            {"angular_acceleration_max", optional_number(limits.angular_acceleration_max)}}},
          {"provenance", provenance}};
}

// The columns of a robot's log.jsonl array and of robots.csv (after t and robot).
constexpr std::array<const char*, 16> kRobotFields = {
    "x",         "y",         "yaw",           "vx",          "vy",    "v_forward",
    "v_lateral", "yaw_rate",  "wheel_left",    "wheel_right", "cmd_v", "cmd_omega",
    "err_along", "err_cross", "goal_distance", "reached"};

}  // namespace

nlohmann::json CollisionMonitorJson(const CollisionMonitorConfig& monitor) {
  return {{"horizon", monitor.horizon},
          {"step", monitor.step},
          {"margin", monitor.margin},
          {"predict_bodies", monitor.predict_bodies},
          {"creep_speed", monitor.creep_speed}};
}

EpisodeLog::EpisodeLog(const std::string& out_dir, bool log_entities)
    : out_dir_(out_dir),
      log_entities_(log_entities),
      log_(PathIn(out_dir, "log.jsonl")),
      plans_(PathIn(out_dir, "plans.jsonl")),
      events_(PathIn(out_dir, "events.jsonl")),
      robots_csv_(PathIn(out_dir, "robots.csv")) {}

void EpisodeLog::WriteHeader(const Scenario& scenario, const EpisodeConfig& config, uint64_t seed,
                             const std::string& planner, const std::vector<Route>& routes) {
  const double duration = config.duration > 0 ? config.duration : scenario.duration;
  std::string csv_header = "t,robot";
  for (const char* field : kRobotFields) csv_header += std::string(",") + field;
  robots_csv_.Write(csv_header);
  ordered_json header = {
      {"type", "header"},
      {"schema", "sage-log/1"},
      {"scenario", scenario.name},
      {"planner", planner},
      {"seed", seed},
      {"config", ConfigJson(config, duration, scenario)},
      {"robot_fields", kRobotFields},
      {"entity_fields", {"x", "y", "heading"}},
      {"entities_logged", log_entities_},
  };
  ordered_json route_points = ordered_json::array();
  for (const Route& route : routes) {
    ordered_json points = ordered_json::array();
    for (const Eigen::Vector2d& p : route.points) points.push_back(ToJson(p));
    route_points.push_back(points);
  }
  header["routes"] = route_points;
  log_.Write(header.dump());
}

void EpisodeLog::WriteTick(const TickSnapshot& tick) {
  std::string& s = line_;
  s.clear();
  s += "{\"t\":";
  AppendNumber(s, tick.time);
  s += ",\"r\":[";
  for (size_t j = 0; j < tick.robots.size(); ++j) {
    const RobotTickState& r = tick.robots[j];
    if (j) s += ',';
    s += '[';
    const double values[] = {r.pose.position.x(),
                             r.pose.position.y(),
                             r.pose.yaw,
                             r.velocity.x(),
                             r.velocity.y(),
                             r.forward,
                             r.lateral,
                             r.yaw_rate,
                             r.left_wheel,
                             r.right_wheel,
                             r.command.v,
                             r.command.omega,
                             r.command.error.along,
                             r.command.error.cross,
                             r.goal_distance};
    for (double v : values) {
      AppendNumber(s, v);
      s += ',';
    }
    s += r.reached ? '1' : '0';
    s += ']';
    std::string& row = csv_line_;
    row.clear();
    AppendNumber(row, tick.time);
    row += ',' + std::to_string(j);
    for (double v : values) {
      row += ',';
      AppendNumber(row, v);
    }
    row += r.reached ? ",1" : ",0";
    robots_csv_.Write(row);
  }
  s += ']';
  if (log_entities_) {
    s += ",\"e\":[";
    const std::vector<EntityState>& entities = *tick.entities;
    for (size_t k = 0; k < entities.size(); ++k) {
      if (k) s += ',';
      s += '[';
      AppendNumber(s, entities[k].position.x());
      s += ',';
      AppendNumber(s, entities[k].position.y());
      s += ',';
      AppendNumber(s, entities[k].heading);
      s += ']';
    }
    s += ']';
  }
  s += '}';
  log_.Write(s);
}

void EpisodeLog::WritePlan(double t, const PlanSet& plan, const std::string& planner) {
  ordered_json chosen = ordered_json::array();
  for (const VelocitySequence& v : plan.chosen) {
    ordered_json steps = ordered_json::array();
    for (const Eigen::Vector2d& x : v) steps.push_back(ToJson(x));
    chosen.push_back(steps);
  }
  // One array per term, parallel to sample_energy (unweighted; empty where not computed).
  ordered_json terms = {{"col", ordered_json::array()},
                        {"soc", ordered_json::array()},
                        {"kin", ordered_json::array()},
                        {"goal", ordered_json::array()},
                        {"obs", ordered_json::array()}};
  for (const EnergyBreakdown& b : plan.sample_energy_terms) {
    terms["col"].push_back(b.col);
    terms["soc"].push_back(b.soc);
    terms["kin"].push_back(b.kin);
    terms["goal"].push_back(b.goal);
    terms["obs"].push_back(b.obs);
  }
  ordered_json record = {{"t", t},
                         {"planner", planner},
                         {"samples", plan.robot_samples.size()},
                         {"chosen_sample", plan.chosen_sample},
                         {"choice", plan.choice},
                         {"sample_energy", plan.sample_energy},
                         {"sample_energy_terms", terms},
                         {"chosen", chosen}};
  plans_.Write(record.dump());
}

void EpisodeLog::WriteEvent(const ViolationEvent& e) {
  static const char* kOwner[] = {"none", "robot", "entity", "wall", "floor"};
  ordered_json record = {{"start", e.start},
                         {"end", e.end},
                         {"duration", e.end - e.start},
                         {"kind", std::string(ViolationKindName(e.kind))},
                         {"robot", e.robot},
                         {"other", kOwner[static_cast<int>(e.other)]},
                         {"other_index", e.other_index},
                         {"peak", e.peak}};
  if (e.other == GeomOwner::kEntity) {
    record["other_role"] = std::string(TraitsOf(e.other_role).name);
  }
  if (IsContact(e.kind)) {
    record["at_fault"] = e.at_fault;
    record["robot_approach"] = e.robot_approach;
    record["other_approach"] = e.other_approach;
  }
  events_.Write(record.dump());
}

void EpisodeLog::WritePhysicsWarning(double t, const PhysicsWarning& warning) {
  const ordered_json record = {{"start", t},
                               {"end", t},
                               {"duration", 0.0},
                               {"kind", "physics_warning"},
                               {"robot", -1},
                               {"warning", warning.name},
                               {"count", warning.count},
                               {"info", warning.info},
                               {"fatal", warning.fatal}};
  events_.Write(record.dump());
}

void EpisodeLog::WriteSummary(const Scenario& scenario, const EpisodeConfig& config, uint64_t seed,
                              const std::string& planner, const EpisodeResult& result) {
  const double duration = config.duration > 0 ? config.duration : scenario.duration;
  ordered_json robots = ordered_json::array();
  int successes = 0, reached = 0;
  for (const RobotMetrics& m : result.robots) {
    robots.push_back(RobotMetricsJson(m));
    successes += m.success();
    reached += m.reached;
  }
  const ordered_json outcomes = OutcomeSharesJson(result.robots);
  ordered_json counts = ordered_json::object();
  for (int k = 0; k < kNumViolationKinds; ++k) {
    counts[std::string(ViolationKindName(static_cast<ViolationKind>(k)))] =
        result.violation_counts[k];
  }
  const double n = std::max<size_t>(result.robots.size(), 1);
  const PlannerStats& ps = result.planner;
  ordered_json summary = {
      {"schema", "sage-summary/1"},
      {"status", result.failed ? "failed" : "completed"},
      {"failure", result.failure},
      {"scenario_name", scenario.name},
      {"seed", seed},
      {"git_revision", GitRevision()},
      {"planner",
       {{"name", planner},
        {"calls", ps.calls},
        {"latency_ms",
         {{"mean", ps.mean_ms}, {"p50", ps.p50_ms}, {"p95", ps.p95_ms}, {"max", ps.max_ms}}},
        {"split_ms",
         {{"encoder", ps.mean_split.encoder_ms},
          {"denoiser", ps.mean_split.denoiser_ms},
          {"guidance", ps.mean_split.guidance_ms}}},
        {"deadline_misses", ps.deadline_misses}}},
      {"episode",
       {{"sim_time", result.sim_time},
        {"physics_steps", result.physics_steps},
        {"wall_seconds", result.wall_seconds},
        {"physics_wall_seconds", result.physics_wall_seconds},
        {"real_time_factor", result.sim_time / std::max(result.wall_seconds, 1e-9)},
        {"success_rate", successes / n},
        {"goal_rate", reached / n},
        {"outcomes", outcomes},
        {"violation_intervals", counts}}},
      {"robots", robots},
      {"config", ConfigJson(config, duration, scenario)},
      {"scenario", ordered_json::parse(ScenarioToJson(scenario))},
  };
  if (!result.plan_check.empty()) {
    ordered_json checks = ordered_json::array();
    for (const RobotPlanCheck& c : result.plan_check) {
      ordered_json steps = ordered_json::array();
      for (const PlanStepCheck& s : c.steps) {
        steps.push_back({{"t", s.time},
                         {"planned",
                          {{"speed", s.planned_speed},
                           {"lateral", s.planned_lateral},
                           {"yaw_rate", s.planned_yaw_rate},
                           {"position", ToJson(s.planned_position)}}},
                         {"executed",
                          {{"speed", s.executed_speed},
                           {"lateral", s.executed_lateral},
                           {"yaw_rate", s.executed_yaw_rate},
                           {"position", ToJson(s.executed_position)}}},
                         {"position_error", s.position_error}});
      }
      checks.push_back({{"planned_violations", KinematicViolationsJson(c.planned)},
                        {"executed_violations", KinematicViolationsJson(c.executed)},
                        {"steps", steps}});
    }
    summary["plan_check"] = checks;
  }
  WriteFileAtomically(PathIn(out_dir_, "summary.json"), summary.dump(2) + "\n");
}

}  // namespace sage
