// Executing a plan open loop from Python: the robots' velocities as a numpy array in, the
// feasibility report (planned against executed kinematics, per step) as numpy arrays out.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindExecutePlan(pybind11::module_& m);

}  // namespace sage::python
