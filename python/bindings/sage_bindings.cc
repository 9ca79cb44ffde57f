#include "python/bindings/sage_bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <exception>
#include <memory>
#include <string>

#include "common/input_error.h"
#include "python/bindings/observation_arrays.h"
#include "sage_core/planners/sage_planner.h"
#include "sage_core/runtime.h"

namespace sage::python {
namespace {

namespace py = pybind11;

// [S, A, 12, 2] of S joint samples over A agents.
py::array_t<double> SampleArray(const std::vector<JointSample>& samples, size_t agents) {
  const auto s = static_cast<py::ssize_t>(samples.size());
  const auto a = static_cast<py::ssize_t>(agents);
  py::array_t<double> out({s, a, py::ssize_t{kPredSteps}, py::ssize_t{2}});
  auto o = out.mutable_unchecked<4>();
  for (py::ssize_t k = 0; k < s; ++k) {
    for (py::ssize_t j = 0; j < a; ++j) {
      for (py::ssize_t t = 0; t < kPredSteps; ++t) {
        o(k, j, t, 0) = samples[k][j][t].x();
        o(k, j, t, 1) = samples[k][j][t].y();
      }
    }
  }
  return out;
}

class PythonSagePlanner {
 public:
  PythonSagePlanner(const std::string& checkpoint, int samples, int stride, double lambda,
                    bool guided, const std::string& selection, int threads,
                    const std::string& frame, const std::string& arrival) {
    if (const std::string problem = SelectionRuleProblem(selection); !problem.empty()) {
      throw InputError("selection: " + problem);
    }
    if (const std::string problem = FrameProblem(frame); !problem.empty()) {
      throw InputError("frame: " + problem);
    }
    if (const std::string problem = ArrivalProblem(arrival); !problem.empty()) {
      throw InputError("arrival: " + problem);
    }
    if (samples < 1 || samples > kMaxPlanSamples) {
      throw InputError("samples: must be in [1, " + std::to_string(kMaxPlanSamples) + "]");
    }
    if (stride < 1 || stride > kMaxPlanStride) {
      throw InputError("stride: must be in [1, " + std::to_string(kMaxPlanStride) + "]");
    }
    if (!std::isfinite(lambda) || lambda < 0.0) throw InputError("lambda: must be finite and >= 0");
    if (threads < 0 || threads > 256) throw InputError("threads: must be in [0, 256]");
    ConfigureRuntime(threads);
    SagePlannerConfig config;
    config.checkpoint = checkpoint;
    config.num_samples = samples;
    config.stride = stride;
    config.guidance.lambda = lambda;
    config.guided = guided;
    config.selection = selection;
    config.frame = frame;
    config.arrival = arrival;
    py::gil_scoped_release release;
    planner_ = std::make_unique<SagePlanner>(config);
  }

  py::dict Plan(const py::dict& observation_dict, uint64_t seed) {
    const Observation observation = ObservationFromPython(observation_dict);
    PlanSet plans;
    {
      py::gil_scoped_release release;
      plans = planner_->Plan(observation, seed);
    }
    py::dict out;
    out["samples"] = SampleArray(plans.robot_samples, observation.robots.size());
    out["entity_samples"] = SampleArray(plans.entity_samples, observation.entities.size());
    const py::array_t<double> chosen = SampleArray({plans.chosen}, observation.robots.size());
    out["plan"] = chosen[py::int_(0)];
    out["chosen"] = plans.chosen_sample;
    out["choice"] = plans.choice;
    const auto s = static_cast<py::ssize_t>(plans.sample_energy.size());
    py::array_t<double> energy(s);
    py::dict terms;
    py::array_t<double> col(s), soc(s), kin(s), goal(s), obs(s);
    for (py::ssize_t k = 0; k < s; ++k) {
      energy.mutable_at(k) = plans.sample_energy[k];
      const EnergyBreakdown& b = plans.sample_energy_terms.at(k);
      col.mutable_at(k) = b.col;
      soc.mutable_at(k) = b.soc;
      kin.mutable_at(k) = b.kin;
      goal.mutable_at(k) = b.goal;
      obs.mutable_at(k) = b.obs;
    }
    terms["col"] = col;
    terms["soc"] = soc;
    terms["kin"] = kin;
    terms["goal"] = goal;
    terms["obs"] = obs;
    out["energy"] = energy;
    out["energy_terms"] = terms;
    out["total_ms"] = plans.timing.total_ms;
    return out;
  }

  std::string Name() const { return planner_->Name(); }

 private:
  std::unique_ptr<SagePlanner> planner_;
};

}  // namespace

void BindSagePlanner(py::module_& m) {
  // The harness's InputError class (from _core), so that one except clause catches both.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object error = py::module_::import("sage_harness._core").attr("InputError");
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  py::class_<PythonSagePlanner>(m, "SagePlanner",
                                R"(SAGE with a checkpoint, planning from observation dicts.

plan(observation, seed) returns {"samples" [S, N_r, 12, 2], "entity_samples" [S, N_e, 12, 2]
(world-frame m/s), "energy" [S] (guidance energy J), "energy_terms" {col, soc, kin, goal, obs:
[S]}, "chosen" (index), "plan" [N_r, 12, 2] (the chosen sample), "choice", "total_ms"}. Calling
the planner, planner(observation, seed), returns the plan alone, so it serves as the planner of
run_episode or the policy of Env. The GIL is released while it samples.)")
      .def(py::init<const std::string&, int, int, double, bool, const std::string&, int,
                    const std::string&, const std::string&>(),
           py::arg("checkpoint"), py::kw_only(), py::arg("samples") = 20, py::arg("stride") = 10,
           py::arg("guidance_lambda") = 0.05, py::arg("guided") = true,
           py::arg("selection") = "lowest_energy", py::arg("threads") = 1,
           py::arg("frame") = SagePlannerConfig().frame,
           py::arg("arrival") = SagePlannerConfig().arrival)
      .def("plan", &PythonSagePlanner::Plan, py::arg("observation"), py::arg("seed") = 0)
      .def(
          "__call__",
          // The plan by value: an accessor into the temporary dict would dangle.
          [](PythonSagePlanner& p, const py::dict& observation, uint64_t seed) -> py::object {
            const py::dict plans = p.Plan(observation, seed);
            return plans["plan"];
          },
          py::arg("observation"), py::arg("seed") = 0)
      .def_property_readonly("name", &PythonSagePlanner::Name);
}

}  // namespace sage::python

PYBIND11_MODULE(_sage_core, m) {
  m.doc() = "SAGE from Python (LibTorch); use sage_harness.sage.";
  sage::python::BindSagePlanner(m);
}
