#include "python/bindings/run_episode_bindings.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "common/input_error.h"
#include "harness/episode.h"
#include "harness/recording_hook.h"
#include "python/bindings/episode_arguments.h"
#include "python/bindings/observation_arrays.h"
#include "python/bindings/python_planner.h"
#include "world/scenario.h"

namespace sage::python {
namespace {

namespace py = pybind11;

py::dict RunWithPythonPlanner(const Scenario& scenario, const py::object& planner,
                              const std::string& out_dir, std::optional<uint64_t> seed,
                              std::optional<double> duration, const std::string& video,
                              const std::string& name) {
  if (!PyCallable_Check(planner.ptr())) {
    throw InputError("planner: expected a callable (observation, seed) -> velocities, got " +
                     py::str(planner.get_type()).cast<std::string>());
  }
  EpisodeConfig config = EpisodeConfigFromArguments(seed, duration);
  config.provenance["planner"] = "Python callable " + name;
  PythonPlanner python_planner(planner, name);
  std::unique_ptr<RecordingHook> recorder = VideoRecorder(video, scenario, config);
  EpisodeResult result;
  {
    py::gil_scoped_release release;  // the planner takes it back for each call
    result = RunEpisode(scenario, python_planner, config, out_dir, recorder.get());
  }
  python_planner.RethrowPythonError();
  py::dict out = EpisodeResultToPython(result);
  out["plans"] = result.planner.calls;
  out["video"] = video;
  return out;
}

}  // namespace

void BindRunEpisode(py::module_& m) {
  const std::string doc =
      std::string(R"(Runs one closed-loop episode with a planner written in Python.

planner(observation, seed) is called at every replanning instant (every 0.4 s of simulated
time) and returns the robots' velocities, a float array [N_r, 12, 2] (world frame, m/s at
0.4 s steps); the tracking controller executes the plan at 50 Hz on the MuJoCo robots and the
monitors and logs are those of sage_run: out_dir receives scene.xml, log.jsonl, robots.csv,
plans.jsonl, events.jsonl and summary.json, and `video` (a path, optional) an MP4 of the
episode. Returns the summary's robot metrics ("robots", each with "outcome"), "failed",
"failure", "sim_time", "wall_seconds", "plans", "out_dir", "video". An exception raised by the
planner ends the episode (its logs say so) and is raised again here; a result that is not a
plan raises InputError naming it.

)") + ObservationDoc();
  m.def("run_episode", &RunWithPythonPlanner, py::arg("scenario"), py::arg("planner"),
        py::arg("out_dir"), py::kw_only(), py::arg("seed") = py::none(),
        py::arg("duration") = py::none(), py::arg("video") = "", py::arg("name") = "python_planner",
        doc.c_str());
}

}  // namespace sage::python
