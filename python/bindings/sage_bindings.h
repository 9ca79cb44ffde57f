// SAGE from Python (sage_harness._sage_core, imported through sage_harness.sage so that LibTorch
// loads only when asked for): load a checkpoint, plan from an observation dict, and read the
// samples, their energies and the chosen plan as numpy arrays.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindSagePlanner(pybind11::module_& m);

}  // namespace sage::python
