// What a planner sees, for Python: an Observation (sage_core/observation.h) as a dict of numpy
// arrays with documented shapes and units, the same data the C++ planners get.
#pragma once

#include <pybind11/pybind11.h>

#include "sage_core/observation.h"

namespace sage::python {

// {"time": s, "profile": {...}, "robots": {...}, "entities": {...}, "obstacles": {...}}; see
// ObservationDoc() for every array's shape and unit.
pybind11::dict ObservationToPython(const Observation& observation);

// The inverse: an observation dict (as ObservationToPython makes, or built by hand with the same
// keys, shapes and units) back into an Observation. Throws InputError naming the key
// ("observation.robots.history: expected shape (2, 8, 2), got (2, 8)") for a missing key, another
// shape or a non-finite value. entities and obstacles may be omitted (none).
Observation ObservationFromPython(const pybind11::dict& observation);

// The layout of ObservationToPython's dict, for docstrings.
const char* ObservationDoc();

}  // namespace sage::python
