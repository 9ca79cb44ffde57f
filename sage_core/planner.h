// The one planner interface of the project: an observation in, sampled plans and the chosen plan
// out. Implemented by SAGE, Constant Velocity and Social Force; the harness depends only on this.
#pragma once

#include <cstdint>
#include <string>

#include "sage_core/observation.h"
#include "sage_core/plan.h"

namespace sage {

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string Name() const = 0;
  // Deterministic given (observation, seed). May throw std::exception on failure; the harness
  // records the failure and stops the episode.
  virtual PlanSet Plan(const Observation& observation, uint64_t seed) = 0;
};

}  // namespace sage
