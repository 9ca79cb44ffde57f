#include "harness/plan_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/input_error.h"
#include "common/input_file.h"
#include "common/json_document.h"
#include "common/json_reader.h"
#include "harness/mujoco_handles.h"

namespace sage {
namespace {

using nlohmann::json;

PlanFile ReadPlanFile(const json& root, const std::string& source) {
  const JsonReader r(source);
  r.ExpectObject(root, "");
  r.CheckKeys(root, "", {"schema", "dt", "robots", "comment"});
  PlanFile plan;
  if (const json* dt = JsonReader::Optional(root, "dt")) {
    plan.dt = r.Number(*dt, "dt");
    if (std::abs(plan.dt - kStepDt) > 1e-9) {
      r.Fail("dt", "plans are sampled at " + std::to_string(kStepDt) + " s");
    }
  }
  const json& robots = r.Array(r.Required(root, "", "robots"), "robots");
  if (robots.empty()) r.Fail("robots", "must list at least one robot");
  for (size_t j = 0; j < robots.size(); ++j) {
    const std::string field = JsonElement("robots", j);
    r.ExpectObject(robots[j], field);
    const std::string velocities = JsonChild(field, "velocities");
    const json& v = r.Array(r.Required(robots[j], field, "velocities"), velocities);
    if (v.size() != static_cast<size_t>(kPredSteps)) {
      r.Fail(velocities, "expected an array of " + std::to_string(kPredSteps) + " [vx, vy] pairs");
    }
    VelocitySequence sequence;
    for (int t = 0; t < kPredSteps; ++t) {
      const std::array<double, 2> p = r.Pair(v[t], JsonElement(velocities, t));
      sequence[t] = {p[0], p[1]};
    }
    plan.robots.push_back(sequence);
  }
  return plan;
}

}  // namespace

PlanFile ParsePlanFile(const std::string& text, const std::string& source) {
  return ReadAs<HarnessError>(
      [&] { return ReadPlanFile(ParseJsonDocument(text, source), source); });
}

PlanFile LoadPlanFile(const std::string& path) {
  return ParsePlanFile(ReadAs<HarnessError>([&] { return ReadInputFile(path); }), path);
}

}  // namespace sage
