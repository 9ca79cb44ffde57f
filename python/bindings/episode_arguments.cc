#include "python/bindings/episode_arguments.h"

#include <cmath>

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
