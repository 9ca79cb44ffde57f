#include "harness/plan_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "harness/mujoco_handles.h"
#include "mjcf/json_document.h"

namespace sage {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw HarnessError(source + ": " + field + ": " + what);
}

double Number(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_number()) Fail(source, field, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(source, field, "not a finite number");
  return v;
}

}  // namespace

PlanFile ParsePlanFile(const std::string& text, const std::string& source) {
  json root;
  try {
    root = ParseJsonDocument(text, source);
  } catch (const JsonDocumentError& e) {
    throw HarnessError(e.what());
  }
  if (!root.is_object()) Fail(source, "(root)", "expected an object");
  for (const auto& [key, value] : root.items()) {
    if (key != "schema" && key != "dt" && key != "robots" && key != "comment") {
      Fail(source, key, "unknown field");
    }
  }
  PlanFile plan;
  if (root.contains("dt")) {
    plan.dt = Number(root["dt"], source, "dt");
    if (std::abs(plan.dt - kStepDt) > 1e-9) {
      Fail(source, "dt", "plans are sampled at " + std::to_string(kStepDt) + " s");
    }
  }
  if (!root.contains("robots")) Fail(source, "robots", "missing required field");
  const json& robots = root["robots"];
  if (!robots.is_array() || robots.empty()) Fail(source, "robots", "expected a non-empty array");
  for (size_t j = 0; j < robots.size(); ++j) {
    const std::string field = "robots[" + std::to_string(j) + "]";
    const json& r = robots[j];
    if (!r.is_object() || !r.contains("velocities")) {
      Fail(source, field + ".velocities", "missing required field");
    }
    const json& v = r["velocities"];
    if (!v.is_array() || v.size() != static_cast<size_t>(kPredSteps)) {
      Fail(source, field + ".velocities",
           "expected an array of " + std::to_string(kPredSteps) + " [vx, vy] pairs");
    }
    VelocitySequence sequence;
    for (int t = 0; t < kPredSteps; ++t) {
      const std::string step = field + ".velocities[" + std::to_string(t) + "]";
      if (!v[t].is_array() || v[t].size() != 2) Fail(source, step, "expected [vx, vy]");
      sequence[t] = {Number(v[t][0], source, step + "[0]"), Number(v[t][1], source, step + "[1]")};
    }
    plan.robots.push_back(sequence);
  }
  return plan;
}

PlanFile LoadPlanFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HarnessError(path + ": cannot open plan file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParsePlanFile(buffer.str(), path);
}

}  // namespace sage
