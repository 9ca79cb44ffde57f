// Closed-loop episodes from Python: a planner written in Python (a callable) drives the robots
// through the C++ loop, with the same monitors, logs and, optionally, the same video.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindRunEpisode(pybind11::module_& m);

}  // namespace sage::python
