// The step-wise episode for Python (sage_harness._core._Episode), on which the gymnasium-style
// sage_harness.Env is built: the observation out, the plan in, the GIL released while it runs.
#pragma once

#include <pybind11/pybind11.h>

namespace sage::python {

void BindStepwiseEpisode(pybind11::module_& m);

}  // namespace sage::python
