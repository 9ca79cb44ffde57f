// sage_harness._core: the C++ harness as a Python extension (pybind11). The package
// python/sage_harness/ re-exports it with the pure-Python helpers.
#include <pybind11/pybind11.h>

#include "python/bindings/env_bindings.h"
#include "python/bindings/execute_plan_bindings.h"
#include "python/bindings/python_errors.h"
#include "python/bindings/run_episode_bindings.h"
#include "python/bindings/scenario_bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "The SAGE embodied harness: scenarios, MJCF and plan execution (C++ core).";
  sage::python::BindErrors(m);
  sage::python::BindScenario(m);
  sage::python::BindExecutePlan(m);
  sage::python::BindRunEpisode(m);
  sage::python::BindStepwiseEpisode(m);
}
