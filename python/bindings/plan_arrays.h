// Plans between numpy and the harness: a float array [N_r, 12, 2] of world-frame velocities
// (m/s at 0.4 s steps), checked as plan files are, into the robots' velocity sequences.
#pragma once

#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "sage_core/plan.h"

namespace sage::python {

// A numpy-style shape for error messages, "(3, 12, 2)" or "(5,)"; a negative dimension, one of
// free length, reads "n".
std::string ShapeText(const std::vector<pybind11::ssize_t>& shape);

// Throws InputError("<what>: expected shape (N_r, 12, 2) ...") for another shape or a
// non-numeric array, and "<what>[j, t, c]: not a finite number" for NaN or infinity.
JointSample VelocitiesFromArray(const pybind11::handle& velocities, size_t num_robots,
                                const std::string& what);

}  // namespace sage::python
