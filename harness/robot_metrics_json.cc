#include "harness/robot_metrics_json.h"

#include <string>

#include "common/proportion_interval.h"

namespace sage {

nlohmann::ordered_json KinematicViolationsJson(const KinematicViolationCounts& c) {
  return {{"steps", c.steps},
          {"speed", c.speed},
          {"lateral", c.lateral},
          {"yaw_rate", c.yaw_rate},
          {"max_speed", c.max_speed},
          {"max_lateral", c.max_lateral},
          {"max_yaw_rate", c.max_yaw_rate},
          {"feasible", c.feasible()}};
}

namespace {

const char* DoneReasonName(DoneReason reason) {
  switch (reason) {
    case DoneReason::kNotDone:
      return "not_done";
    case DoneReason::kGoal:
      return "goal";
    case DoneReason::kTimeLimit:
      return "time_limit";
    case DoneReason::kCollision:
      return "collision";
  }
  return "not_done";
}

nlohmann::ordered_json ShareJson(long k, long n) {
  const ProportionInterval p = WilsonInterval(k, n);
  return {{"count", k}, {"share", p.share}, {"ci95", {p.low, p.high}}};
}

}  // namespace

nlohmann::ordered_json OutcomeSharesJson(const std::vector<RobotMetrics>& robots) {
  long success = 0, collision = 0, timeout = 0, stuck = 0;
  for (const RobotMetrics& m : robots) {
    success += m.outcome == EpisodeOutcome::kSuccess;
    collision += m.outcome == EpisodeOutcome::kCollision;
    timeout += m.outcome == EpisodeOutcome::kTimeout;
    stuck += m.stuck;
  }
  const long n = static_cast<long>(robots.size());
  return {{"robots", n},
          {"success", ShareJson(success, n)},
          {"collision", ShareJson(collision, n)},
          {"timeout", ShareJson(timeout, n)},
          {"stuck", ShareJson(stuck, n)}};
}

nlohmann::ordered_json RobotMetricsJson(const RobotMetrics& m) {
  return {
      {"outcome", std::string(EpisodeOutcomeName(m.outcome))},
      {"success", m.success()},
      {"stuck", m.stuck},
      {"time_limit", m.time_limit},
      {"done_time", m.done_time},
      {"done_reason", DoneReasonName(m.done_reason)},
      {"first_at_fault_time", m.first_at_fault_time},
      {"at_fault",
       {{"entity", m.at_fault_entity},
        {"robot", m.at_fault_robot},
        {"wall", m.at_fault_wall},
        {"total", m.at_fault()}}},
      {"hit_by", m.hit_by},
      {"reached", m.reached},
      {"time_to_goal", m.time_to_goal},
      {"final_goal_distance", m.final_goal_distance},
      {"path_length", m.path_length},
      {"shortest_path", m.shortest_path},
      {"spl", m.spl},
      {"mean_speed", m.mean_speed},
      {"max_speed", m.max_speed},
      {"mean_acceleration", m.mean_acceleration},
      {"max_acceleration", m.max_acceleration},
      {"rms_jerk", m.rms_jerk},
      {"stalled_time", m.stalled_time},
      {"monitor_slowed_time", m.monitor_slowed_time},
      {"monitor_wall_time", m.monitor_wall_time},
      {"speed_violation_rate", m.speed_violation_rate},
      {"lateral_violation_rate", m.lateral_violation_rate},
      {"yaw_rate_violation_rate", m.yaw_rate_violation_rate},
      {"max_lateral_slip", m.max_lateral_slip},
      {"max_yaw_rate", m.max_yaw_rate},
      {"margin_breach_rate", m.margin_breach_rate},
      {"svr", m.svr},
      {"pir", m.pir},
      {"interaction_pair_ticks", m.interaction_pair_ticks},
      {"zone_share",
       {{"intimate", m.zone_share[0]}, {"personal", m.zone_share[1]}, {"social", m.zone_share[2]}}},
      {"min_entity_distance", m.min_entity_distance},
      {"min_entity_clearance", m.min_entity_clearance},
      {"min_robot_distance", m.min_robot_distance},
      {"min_wall_clearance", m.min_wall_clearance},
      {"contacts",
       {{"entity", m.contacts_entity},
        {"entity_PHA", m.contacts_entity_by_role[0]},
        {"entity_HNAA", m.contacts_entity_by_role[1]},
        {"entity_SSAA", m.contacts_entity_by_role[2]},
        {"robot", m.contacts_robot},
        {"wall", m.contacts_wall}}},
      {"tracking_error",
       {{"mean", m.mean_tracking_error},
        {"max", m.max_tracking_error},
        {"samples", m.tracking_samples}}},
      {"plan_violation_rate",
       {{"steps", m.planned_steps},
        {"speed", m.plan_speed_violation_rate},
        {"lateral", m.plan_lateral_violation_rate},
        {"yaw_rate", m.plan_yaw_rate_violation_rate}}},
  };
}

}  // namespace sage
