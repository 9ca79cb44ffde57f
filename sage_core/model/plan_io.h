// The scene and plan JSON files of sage_plan (format in sage_core/model/PLAN_FORMAT.md): an
// Observation read with one-line errors naming the file and field, and a PlanSet written out.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sage_core/observation.h"
#include "sage_core/plan.h"

namespace sage {

// `what` names the source (the file) in errors (ModelError).
Observation ObservationFromJson(const nlohmann::json& json, const std::string& what);
Observation ReadObservationFile(const std::string& path);

// The plan with its samples (velocities and integrated positions), energies and timing.
nlohmann::json PlanToJson(const PlanSet& plan, const Observation& observation);

}  // namespace sage
