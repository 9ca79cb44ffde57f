#include "sage_core/model/plan_io.h"

#include <cmath>

#include "mjcf/roles.h"
#include "mjcf/safety_profile.h"
#include "sage_core/model/json_fields.h"
#include "sage_core/model/model_error.h"

namespace sage {
namespace {

Eigen::Vector2d Point(JsonFields& f, const std::string& key, const nlohmann::json& parent,
                      bool required, const Eigen::Vector2d& fallback) {
  f.Accept(key);
  if (!parent.contains(key)) {
    if (required) f.Fail(key, "is missing");
    return fallback;
  }
  const nlohmann::json& j = parent.at(key);
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    f.Fail(key, "must be [x, y]");
  }
  const Eigen::Vector2d p(j[0].get<double>(), j[1].get<double>());
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) f.Fail(key, "must be finite");
  return p;
}

// Reads an 8-entry history (oldest first, null = not observed; the last entry must be given).
// Unobserved steps hold the next observed position (the Observation convention).
void ReadHistory(JsonFields& f, const nlohmann::json& parent, const std::string& what,
                 const std::string& path, History& history, HistoryMask& valid) {
  const nlohmann::json& h = f.Array("history", true);
  if (h.size() != static_cast<size_t>(kObsSteps)) {
    f.Fail("history", "must have " + std::to_string(kObsSteps) + " entries (oldest first), has " +
                          std::to_string(h.size()));
  }
  for (int t = kObsSteps - 1; t >= 0; --t) {
    const std::string field = path + ".history[" + std::to_string(t) + "]";
    const nlohmann::json& p = h[t];
    if (p.is_null()) {
      if (t == kObsSteps - 1) {
        throw ModelError(what + ": field '" + field + "' must be a position (observed now)");
      }
      valid[t] = false;
      history[t] = history[t + 1];
      continue;
    }
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      throw ModelError(what + ": field '" + field + "' must be [x, y] or null");
    }
    history[t] = Eigen::Vector2d(p[0].get<double>(), p[1].get<double>());
    if (!std::isfinite(history[t].x()) || !std::isfinite(history[t].y())) {
      throw ModelError(what + ": field '" + field + "' must be finite");
    }
    valid[t] = true;
  }
  (void)parent;
}

nlohmann::json Sequence(const VelocitySequence& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& x : v) out.push_back({x.x(), x.y()});
  return out;
}

nlohmann::json Samples(const std::vector<JointSample>& samples) {
  nlohmann::json out = nlohmann::json::array();
  for (const JointSample& s : samples) {
    nlohmann::json agents = nlohmann::json::array();
    for (const VelocitySequence& v : s) agents.push_back(Sequence(v));
    out.push_back(agents);
  }
  return out;
}

}  // namespace

Observation ObservationFromJson(const nlohmann::json& json, const std::string& what) {
  Observation o;
  JsonFields root(json, what, "");
  std::string profile = "sim";
  root.String("profile", profile);
  const auto p = ProfileByName(profile);
  if (!p) root.Fail("profile", "is '" + profile + "', must be eth_ucy, sim or sdd");
  o.profile = *p;
  root.Double("time", o.time, -1e12, 1e12);
  const nlohmann::json& robots = root.Array("robots", true);
  if (robots.empty()) root.Fail("robots", "must list at least one robot");
  for (size_t j = 0; j < robots.size(); ++j) {
    const std::string path = "robots[" + std::to_string(j) + "]";
    JsonFields f(robots[j], what, path);
    RobotObservation r;
    int id = static_cast<int>(j);
    f.Int("id", id, INT32_MIN, INT32_MAX);
    r.id = id;
    r.position = Point(f, "position", robots[j], true, Eigen::Vector2d::Zero());
    r.goal = Point(f, "goal", robots[j], true, Eigen::Vector2d::Zero());
    r.geometry = Point(f, "geometry", robots[j], false, Eigen::Vector2d(0.6, 0.5));
    if (r.geometry.minCoeff() < 0.0) f.Fail("geometry", "must be non-negative");
    if (f.Has("history")) {
      ReadHistory(f, robots[j], what, path, r.history, r.valid);
    } else {
      r.history.fill(r.position);
      r.valid.fill(true);
    }
    const bool have_history_velocity = f.Has("history") && r.valid[kObsSteps - 2];
    const Eigen::Vector2d from_history =
        have_history_velocity
            ? Eigen::Vector2d((r.history[kObsSteps - 1] - r.history[kObsSteps - 2]) / kStepDt)
            : Eigen::Vector2d::Zero();
    r.velocity = Point(f, "velocity", robots[j], false, from_history);
    r.heading = r.velocity.norm() > 1e-9 ? std::atan2(r.velocity.y(), r.velocity.x()) : 0.0;
    f.Double("heading", r.heading, -1e3, 1e3);
    f.RejectUnknown();
    o.robots.push_back(r);
  }
  const nlohmann::json& entities = root.Array("entities");
  for (size_t i = 0; i < entities.size(); ++i) {
    const std::string path = "entities[" + std::to_string(i) + "]";
    JsonFields f(entities[i], what, path);
    EntityObservation e;
    int id = static_cast<int>(i);
    f.Int("id", id, INT32_MIN, INT32_MAX);
    e.id = id;
    std::string role = "PHA";
    f.String("role", role);
    const auto parsed = ParseRole(role);
    if (!parsed || *parsed == Role::kRobot)
      f.Fail("role", "is '" + role + "', must be PHA, HNAA or SSAA");
    e.role = *parsed;
    const RoleTraits& traits = TraitsOf(e.role);
    e.geometry =
        Point(f, "geometry", entities[i], false, Eigen::Vector2d(traits.length, traits.width));
    if (e.geometry.minCoeff() < 0.0) f.Fail("geometry", "must be non-negative");
    ReadHistory(f, entities[i], what, path, e.history, e.valid);
    f.RejectUnknown();
    o.entities.push_back(e);
  }
  root.Accept("comment");
  root.RejectUnknown();
  return o;
}

Observation ReadObservationFile(const std::string& path) {
  return ObservationFromJson(ReadJsonFile(path), path);
}

nlohmann::json PlanToJson(const PlanSet& plan, const Observation& observation) {
  nlohmann::json out;
  nlohmann::json robot_ids = nlohmann::json::array(), entity_ids = nlohmann::json::array();
  for (const auto& r : observation.robots) robot_ids.push_back(r.id);
  for (const auto& e : observation.entities) entity_ids.push_back(e.id);
  out["robot_ids"] = robot_ids;
  out["entity_ids"] = entity_ids;
  out["chosen_sample"] = plan.chosen_sample;
  out["choice"] = plan.choice;
  nlohmann::json chosen = nlohmann::json::array(), positions = nlohmann::json::array();
  for (size_t j = 0; j < plan.chosen.size(); ++j) {
    chosen.push_back(Sequence(plan.chosen[j]));
    nlohmann::json p = nlohmann::json::array();
    for (const auto& x : IntegratePositions(observation.robots[j].position, plan.chosen[j])) {
      p.push_back({x.x(), x.y()});
    }
    positions.push_back(p);
  }
  out["chosen"] = chosen;
  out["chosen_positions"] = positions;
  out["sample_energy"] = plan.sample_energy;
  out["robot_samples"] = Samples(plan.robot_samples);
  out["entity_samples"] = Samples(plan.entity_samples);
  if (!plan.unguided_robot_samples.empty()) {
    out["unguided_robot_samples"] = Samples(plan.unguided_robot_samples);
  }
  out["timing_ms"] = {{"encoder", plan.timing.encoder_ms},
                      {"denoiser", plan.timing.denoiser_ms},
                      {"guidance", plan.timing.guidance_ms},
                      {"total", plan.timing.total_ms}};
  return out;
}

}  // namespace sage
