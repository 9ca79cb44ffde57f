#include "python/bindings/python_planner.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "common/input_error.h"
#include "python/bindings/observation_arrays.h"
#include "python/bindings/plan_arrays.h"

namespace sage::python {

namespace py = pybind11;

PythonPlanner::PythonPlanner(py::object plan, std::string name)
    : plan_(std::move(plan)), name_(std::move(name)) {}

PythonPlanner::~PythonPlanner() {
  py::gil_scoped_acquire gil;
  error_.reset();
  plan_ = py::object();
}

PlanSet PythonPlanner::Plan(const Observation& observation, uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  py::gil_scoped_acquire gil;
  try {
    const py::object result = plan_(ObservationToPython(observation), seed);
    const JointSample sample =
        VelocitiesFromArray(result, observation.robots.size(), name_ + " result");
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return SingleSamplePlan(sample, "from the Python callable", ms);
  } catch (py::error_already_set& e) {
    const std::string what = e.what();
    error_.emplace(std::move(e));
    throw std::runtime_error(name_ + " raised " + what);
  } catch (const InputError& e) {
    bad_result_ = e.what();
    throw;
  }
}

void PythonPlanner::RethrowPythonError() {
  if (!bad_result_.empty()) throw InputError(bad_result_);
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

}  // namespace sage::python
