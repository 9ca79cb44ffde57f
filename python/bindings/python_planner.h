// A planner written in Python: a callable that takes the observation (as numpy arrays) and the
// plan's seed and returns the robots' velocities [N_r, 12, 2], run inside the C++ closed loop.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "sage_core/planner.h"

namespace sage::python {

class PythonPlanner : public Planner {
 public:
  PythonPlanner(pybind11::object plan, std::string name);
  // Destroys the Python references with the GIL held (the planner may outlive the episode's
  // GIL release).
  ~PythonPlanner() override;
  PythonPlanner(const PythonPlanner&) = delete;
  PythonPlanner& operator=(const PythonPlanner&) = delete;

  std::string Name() const override { return name_; }
  // Takes the GIL for the call. A Python exception or a bad result is kept (RethrowPythonError
  // raises it again in the caller's thread) and ends the episode as failed, as any planner
  // failure does.
  PlanSet Plan(const Observation& observation, uint64_t seed) override;

  // Re-raises the planner's Python exception, if it raised one, or the InputError of a result
  // that was not a plan; call with the GIL held.
  void RethrowPythonError();

 private:
  pybind11::object plan_;
  std::string name_;
  std::optional<pybind11::error_already_set> error_;
  std::string bad_result_;  // the InputError of a result that is not a plan
};

}  // namespace sage::python
