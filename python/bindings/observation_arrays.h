// What a planner sees, for Python: an Observation (sage_core/observation.h) as a dict of numpy
// arrays with documented shapes and units, the same data the C++ planners get.
#pragma once

#include <pybind11/pybind11.h>

#include "sage_core/observation.h"

namespace sage::python {

// {"time": s, "profile": {...}, "robots": {...}, "entities": {...}, "obstacles": {...}}; see
// ObservationDoc() for every array's shape and unit.
pybind11::dict ObservationToPython(const Observation& observation);

// The layout of ObservationToPython's dict, for docstrings.
const char* ObservationDoc();

}  // namespace sage::python
