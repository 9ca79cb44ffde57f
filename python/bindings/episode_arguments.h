// What the Python entry points that run an episode share: the episode configuration from their
// keyword arguments (sage_run's defaults otherwise) and the result's common part as Python data.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "harness/episode_types.h"
#include "harness/recording_hook.h"
#include "world/scenario.h"

namespace sage::python {

// EpisodeConfig{} with the seed (default: the scenario's) and the duration (default: the
// scenario's); throws InputError("duration: ...") for a duration that is not a positive number.
EpisodeConfig EpisodeConfigFromArguments(std::optional<uint64_t> seed,
                                         std::optional<double> duration);

// The recorder of an MP4 at `video` (20 frames/s, 640x480, the default overlays) over the
// episode's duration, its folder created, the offscreen buffer in `config` made big enough; null
// when `video` is empty.
std::unique_ptr<RecordingHook> VideoRecorder(const std::string& video, const Scenario& scenario,
                                             EpisodeConfig& config);

// JSON as Python dicts, lists and numbers (through Python's json module).
pybind11::object JsonToPython(const nlohmann::ordered_json& json);

// {"robots": the summary's robot metrics, "failed", "failure", "sim_time", "wall_seconds",
//  "out_dir"}.
pybind11::dict EpisodeResultToPython(const EpisodeResult& result);

}  // namespace sage::python
