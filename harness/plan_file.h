// Plan files: a plan from any planner (robots x 12 x 2 world-frame velocities at 0.4 s) that the
// harness executes open loop to validate its kinematic feasibility. Schema in harness/PLAN_FILE.md.
#pragma once

#include <string>
#include <vector>

#include "sage_core/plan.h"

namespace sage {

struct PlanFile {
  double dt = kStepDt;
  JointSample robots;  // one velocity sequence per robot, in scenario robot order
};

// Throws HarnessError "<file>: <field>: <problem>" (syntax, missing field, wrong type, NaN or
// infinite value, wrong number of steps or components).
PlanFile ParsePlanFile(const std::string& json_text, const std::string& source);
PlanFile LoadPlanFile(const std::string& path);

}  // namespace sage
