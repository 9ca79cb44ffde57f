#include "sage_core/model/plan_io.h"

#include <array>
#include <cmath>

#include "common/input_error.h"
#include "common/json_document.h"
#include "common/json_reader.h"
#include "sage_core/model/model_error.h"
#include "world/roles.h"
#include "world/safety_profile.h"

namespace sage {
namespace {

Eigen::Vector2d Point(JsonFields& f, const std::string& key, bool required,
                      const Eigen::Vector2d& fallback) {
  const nlohmann::json* j = f.Value(key, required);
  if (j == nullptr) return fallback;
  const std::array<double, 2> p = f.reader().Pair(*j, f.FieldName(key));
  return Eigen::Vector2d(p[0], p[1]);
}

// Reads an 8-entry history (oldest first, null = not observed; the last entry must be given).
// Unobserved steps hold the next observed position (the Observation convention).
void ReadHistory(JsonFields& f, History& history, HistoryMask& valid) {
  const nlohmann::json& h = f.Array("history", true);
  if (h.size() != static_cast<size_t>(kObsSteps)) {
    f.Fail("history", "must have " + std::to_string(kObsSteps) + " entries (oldest first), has " +
                          std::to_string(h.size()));
  }
  const std::string path = f.FieldName("history");
  for (int t = kObsSteps - 1; t >= 0; --t) {
    const std::string field = JsonElement(path, t);
    if (h[t].is_null()) {
      if (t == kObsSteps - 1) f.reader().Fail(field, "must be a position (observed now)");
      valid[t] = false;
      history[t] = history[t + 1];
      continue;
    }
    const std::array<double, 2> p = f.reader().Pair(h[t], field);
    history[t] = Eigen::Vector2d(p[0], p[1]);
    valid[t] = true;
  }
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

namespace {

Observation ReadObservation(const nlohmann::json& json, const std::string& what) {
  Observation o;
  JsonFields root(json, what, "");
  std::string profile = "sim";
  root.String("profile", profile);
  const auto p = ProfileByName(profile);
  if (!p) root.Fail("profile", "unknown profile '" + profile + "' (known: eth_ucy, sim, sdd)");
  o.profile = *p;
  root.Double("time", o.time, -1e12, 1e12);
  const nlohmann::json& robots = root.Array("robots", true);
  if (robots.empty()) root.Fail("robots", "must list at least one robot");
  for (size_t j = 0; j < robots.size(); ++j) {
    JsonFields f(robots[j], what, JsonElement("robots", j));
    RobotObservation r;
    int id = static_cast<int>(j);
    f.Int("id", id, INT32_MIN, INT32_MAX);
    r.id = id;
    r.position = Point(f, "position", true, Eigen::Vector2d::Zero());
    r.goal = Point(f, "goal", true, Eigen::Vector2d::Zero());
    if (f.Has("local_goal")) r.local_goal = Point(f, "local_goal", true, r.goal);
    f.Accept("local_goal");
    if (f.Has("current_plan")) {
      const nlohmann::json& plan = f.Array("current_plan", true);
      if (plan.size() != static_cast<size_t>(kPredSteps)) {
        f.Fail("current_plan", "must have " + std::to_string(kPredSteps) + " positions, has " +
                                   std::to_string(plan.size()));
      }
      for (size_t t = 0; t < plan.size(); ++t) {
        const std::array<double, 2> q =
            f.reader().Pair(plan[t], JsonElement(f.FieldName("current_plan"), t));
        r.current_plan.emplace_back(q[0], q[1]);
      }
    }
    f.Accept("current_plan");
    r.geometry = Point(f, "geometry", false, Eigen::Vector2d(0.6, 0.5));
    if (r.geometry.minCoeff() < 0.0) f.Fail("geometry", "must be non-negative");
    f.Accept("history");  // optional for robots
    if (f.Has("history")) {
      ReadHistory(f, r.history, r.valid);
    } else {
      r.history.fill(r.position);
      r.valid.fill(true);
    }
    const bool have_history_velocity = f.Has("history") && r.valid[kObsSteps - 2];
    const Eigen::Vector2d from_history =
        have_history_velocity
            ? Eigen::Vector2d((r.history[kObsSteps - 1] - r.history[kObsSteps - 2]) / kStepDt)
            : Eigen::Vector2d::Zero();
    r.velocity = Point(f, "velocity", false, from_history);
    r.heading = r.velocity.norm() > 1e-9 ? std::atan2(r.velocity.y(), r.velocity.x()) : 0.0;
    f.Double("heading", r.heading, -1e3, 1e3);
    f.RejectUnknown();
    o.robots.push_back(r);
  }
  const nlohmann::json& entities = root.Array("entities");
  for (size_t i = 0; i < entities.size(); ++i) {
    JsonFields f(entities[i], what, JsonElement("entities", i));
    EntityObservation e;
    int id = static_cast<int>(i);
    f.Int("id", id, INT32_MIN, INT32_MAX);
    e.id = id;
    std::string role = "PHA";
    f.String("role", role);
    const auto parsed = ParseRole(role);
    if (!parsed || *parsed == Role::kRobot)
      f.Fail("role", "unknown role '" + role + "' (known: PHA, HNAA, SSAA)");
    e.role = *parsed;
    const RoleTraits& traits = TraitsOf(e.role);
    e.geometry = Point(f, "geometry", false, Eigen::Vector2d(traits.length, traits.width));
    if (e.geometry.minCoeff() < 0.0) f.Fail("geometry", "must be non-negative");
    ReadHistory(f, e.history, e.valid);
    f.RejectUnknown();
    o.entities.push_back(e);
  }
  root.Accept("comment");
  root.RejectUnknown();
  return o;
}

}  // namespace

Observation ObservationFromJson(const nlohmann::json& json, const std::string& what) {
  return ReadAs<ModelError>([&] { return ReadObservation(json, what); });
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
