// Scenarios from Python: load and validate files or JSON text with the C++ parser's one-line
// errors, read a scenario's robots as numpy arrays, write it back as JSON, build its MJCF.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindScenario(pybind11::module_& m);

}  // namespace sage::python
