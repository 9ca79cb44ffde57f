// Builds any of the project's planners from a name and options, so that every program (run,
// tables, embodied runs) offers the same planners with the same spelling.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sage_core/planner.h"

namespace sage {

struct PlannerChoice {
  // "sage", "sage_unguided", "constant_velocity", "constant_velocity_goal", "social_force".
  std::string name = "social_force";
  std::string checkpoint;  // SAGE only
  double lambda = 0.05;    // SAGE guidance scale
  int samples = 20;
  int stride = 10;
  bool two_stage = false;
  bool compute_unguided = false;  // also sample unguided plans (for figures and videos)
  int threads = 0;                // 0: all cores
};

const std::vector<std::string>& PlannerNames();

// Throws std::invalid_argument naming the planner or option when it cannot be built.
std::unique_ptr<Planner> MakePlanner(const PlannerChoice& choice);

}  // namespace sage
