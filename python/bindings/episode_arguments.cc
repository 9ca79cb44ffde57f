#include "python/bindings/episode_arguments.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/input_error.h"
#include "common/number_format.h"
#include "harness/robot_metrics_json.h"

namespace sage::python {

namespace py = pybind11;

EpisodeConfig EpisodeConfigFromArguments(std::optional<uint64_t> seed,
                                         std::optional<double> duration) {
  EpisodeConfig config;
  config.seed = seed;
  if (duration) {
    if (!std::isfinite(*duration) || *duration <= 0.0) {
      throw InputError("duration: must be a positive number of seconds, got " +
                       FormatNumber(*duration));
    }
    config.duration = *duration;
  }
  return config;
}

std::unique_ptr<RecordingHook> VideoRecorder(const std::string& video, const Scenario& scenario,
                                             EpisodeConfig& config) {
  if (video.empty()) return nullptr;
  RecorderOptions options;
  options.fps = 20.0;
  options.mp4_path = video;
  options.duration = config.duration > 0.0 ? config.duration : scenario.duration;
  const std::filesystem::path folder = std::filesystem::path(video).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder);
  config.offscreen_width = std::max(config.offscreen_width, options.width);
  config.offscreen_height = std::max(config.offscreen_height, options.height);
  return std::make_unique<RecordingHook>(options);
}

py::object JsonToPython(const nlohmann::ordered_json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

py::dict EpisodeResultToPython(const EpisodeResult& result) {
  py::list robots;
  for (const RobotMetrics& m : result.robots) robots.append(JsonToPython(RobotMetricsJson(m)));
  py::dict out;
  out["robots"] = robots;
  out["failed"] = result.failed;
  out["failure"] = result.failure;
  out["sim_time"] = result.sim_time;
  out["wall_seconds"] = result.wall_seconds;
  out["out_dir"] = result.out_dir;
  return out;
}

}  // namespace sage::python
