// How the C++ layers' errors reach Python: bad input (sage::InputError and its kinds) as
// sage_harness.InputError, a ValueError whose message is the one line naming file and field.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindErrors(pybind11::module_& m);

}  // namespace sage::python
