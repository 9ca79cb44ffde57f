#include "python/bindings/env_bindings.h"

#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "common/input_error.h"
#include "python/bindings/episode_arguments.h"
#include "python/bindings/observation_arrays.h"
#include "python/bindings/plan_arrays.h"
#include "python/bindings/stepwise_episode.h"
#include "world/scenario.h"

namespace sage::python {
namespace {

namespace py = pybind11;

std::unique_ptr<StepwiseEpisode> StartEpisode(const Scenario& scenario, const std::string& out_dir,
                                              std::optional<uint64_t> seed,
                                              std::optional<double> duration,
                                              const std::string& video) {
  EpisodeConfig config = EpisodeConfigFromArguments(seed, duration);
  config.provenance["planner"] = "sage_harness.Env";
  std::unique_ptr<RecordingHook> recorder = VideoRecorder(video, scenario, config);
  py::gil_scoped_release release;
  return std::make_unique<StepwiseEpisode>(scenario, config, out_dir, std::move(recorder));
}

}  // namespace

void BindStepwiseEpisode(py::module_& m) {
  py::class_<StepwiseEpisode>(m, "_Episode",
                              "One closed-loop episode advanced a planning instant at a time "
                              "(use sage_harness.Env).")
      .def(py::init(&StartEpisode), py::arg("scenario"), py::arg("out_dir"), py::arg("seed"),
           py::arg("duration"), py::arg("video"))
      .def("observation",
           [](const StepwiseEpisode& e) -> py::object {
             if (!e.observation()) return py::none();
             return ObservationToPython(*e.observation());
           })
      .def("step",
           [](StepwiseEpisode& e, const py::object& velocities) {
             if (!e.observation()) throw InputError("step: the episode has ended: reset it");
             const JointSample plan =
                 VelocitiesFromArray(velocities, e.observation()->robots.size(), "plan");
             py::gil_scoped_release release;
             e.Step(plan);
           })
      .def_property_readonly("ended", &StepwiseEpisode::ended)
      .def("result", [](const StepwiseEpisode& e) {
        py::dict out = EpisodeResultToPython(e.result());
        out["plans"] = e.result().planner.calls;
        return out;
      });
}

}  // namespace sage::python
