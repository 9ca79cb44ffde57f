#include "python/bindings/execute_plan_bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>

#include "harness/episode.h"
#include "harness/fixed_plan_planner.h"
#include "harness/plan_file.h"
#include "harness/robot_metrics_json.h"
#include "python/bindings/episode_arguments.h"
#include "python/bindings/plan_arrays.h"
#include "world/scenario.h"

namespace sage::python {
namespace {

namespace py = pybind11;

py::dict PlanCheckArrays(const std::vector<RobotPlanCheck>& checks) {
  const auto n = static_cast<py::ssize_t>(checks.size());
  const auto steps = static_cast<py::ssize_t>(kPredSteps);
  py::array_t<double> time(steps);
  py::array_t<double> position_error({n, steps});
  auto t = time.mutable_unchecked<1>();
  auto e = position_error.mutable_unchecked<2>();
  py::dict as_planned, as_executed;
  for (const bool executed : {false, true}) {
    py::array_t<double> speed({n, steps}), lateral({n, steps}), yaw_rate({n, steps});
    py::array_t<double> position({n, steps, py::ssize_t{2}});
    auto s = speed.mutable_unchecked<2>();
    auto l = lateral.mutable_unchecked<2>();
    auto y = yaw_rate.mutable_unchecked<2>();
    auto p = position.mutable_unchecked<3>();
    for (py::ssize_t j = 0; j < n; ++j) {
      for (py::ssize_t k = 0; k < steps; ++k) {
        const PlanStepCheck& c = checks[j].steps.at(k);
        s(j, k) = executed ? c.executed_speed : c.planned_speed;
        l(j, k) = executed ? c.executed_lateral : c.planned_lateral;
        y(j, k) = executed ? c.executed_yaw_rate : c.planned_yaw_rate;
        const Eigen::Vector2d& q = executed ? c.executed_position : c.planned_position;
        p(j, k, 0) = q.x();
        p(j, k, 1) = q.y();
        e(j, k) = c.position_error;
        t(k) = c.time;
      }
    }
    py::dict& d = executed ? as_executed : as_planned;
    d["speed"] = speed;
    d["lateral"] = lateral;
    d["yaw_rate"] = yaw_rate;
    d["position"] = position;
  }
  py::list planned_violations, executed_violations;
  for (const RobotPlanCheck& c : checks) {
    planned_violations.append(JsonToPython(KinematicViolationsJson(c.planned)));
    executed_violations.append(JsonToPython(KinematicViolationsJson(c.executed)));
  }
  py::dict out;
  out["time"] = time;
  out["planned"] = as_planned;
  out["executed"] = as_executed;
  out["position_error"] = position_error;
  out["planned_violations"] = planned_violations;
  out["executed_violations"] = executed_violations;
  return out;
}

py::dict ExecutePlan(const Scenario& scenario, const py::object& velocities,
                     const std::string& out_dir, std::optional<uint64_t> seed,
                     std::optional<double> duration) {
  PlanFile plan;
  plan.robots = VelocitiesFromArray(velocities, scenario.robots.size(), "velocities");
  FixedPlanPlanner planner(std::move(plan), "velocities");
  // sage_run's defaults, so the numbers equal its --plan-file run's.
  EpisodeConfig config = EpisodeConfigFromArguments(seed, duration);
  config.open_loop = true;
  config.provenance["plan"] = "numpy array (sage_harness.execute_plan)";
  EpisodeResult result;
  {
    // The episode is pure C++: other Python threads run meanwhile.
    py::gil_scoped_release release;
    result = RunEpisode(scenario, planner, config, out_dir);
  }
  py::dict out = EpisodeResultToPython(result);
  for (const auto& [key, value] : PlanCheckArrays(result.plan_check)) out[key] = value;
  return out;
}

}  // namespace

void BindExecutePlan(py::module_& m) {
  m.def(
      "execute_plan", &ExecutePlan, py::arg("scenario"), py::arg("velocities"), py::arg("out_dir"),
      py::kw_only(), py::arg("seed") = py::none(), py::arg("duration") = py::none(),
      R"(Executes a joint plan open loop on the scenario's simulated robots (harness/PLAN_FILE.md).

velocities: float array [N_r, 12, 2], world-frame m/s at dt = 0.4 s, in the scenario's robot
order. Writes the episode's logs to out_dir and returns its feasibility report: "time" [12] (s),
"planned" and "executed" dicts of "speed", "lateral", "yaw_rate" [N_r, 12] (m/s, m/s, rad/s;
executed values are the maxima over each step) and "position" [N_r, 12, 2] (m),
"position_error" [N_r, 12] (m), "planned_violations" / "executed_violations" (per robot, counts
against v_max, v_lat_max, omega_max), "robots" (the summary's robot metrics), "failed",
"failure", "sim_time", "out_dir". The same numbers as `sage_run --plan-file`. Bad input raises
InputError before anything is written.)");
}

}  // namespace sage::python
