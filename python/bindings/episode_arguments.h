// What the Python entry points that run an episode share: the episode configuration from their
// keyword arguments (sage_run's defaults otherwise) and the result's common part as Python data.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>

#include "harness/episode_types.h"

namespace sage::python {

// EpisodeConfig{} with the seed (default: the scenario's) and the duration (default: the
// scenario's); throws InputError("duration: ...") for a duration that is not a positive number.
EpisodeConfig EpisodeConfigFromArguments(std::optional<uint64_t> seed,
                                         std::optional<double> duration);

// JSON as Python dicts, lists and numbers (through Python's json module).
pybind11::object JsonToPython(const nlohmann::ordered_json& json);

// {"robots": the summary's robot metrics, "failed", "failure", "sim_time", "wall_seconds",
//  "out_dir"}.
pybind11::dict EpisodeResultToPython(const EpisodeResult& result);

}  // namespace sage::python
