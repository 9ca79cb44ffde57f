#include "python/bindings/execute_plan_bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "common/number_format.h"
#include "harness/episode.h"
#include "harness/fixed_plan_planner.h"
#include "harness/mujoco_handles.h"
#include "harness/plan_file.h"
#include "harness/robot_metrics_json.h"
#include "world/scenario.h"

namespace sage::python {
namespace {

namespace py = pybind11;

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

// The plan from a float array [N_r, 12, 2] (m/s, world frame), checked as a plan file is: bad
// shapes and non-finite values raise InputError naming the element, before anything runs.
PlanFile PlanFromArray(const py::array& velocities, const Scenario& scenario) {
  const auto n = static_cast<py::ssize_t>(scenario.robots.size());
  if (velocities.ndim() != 3 || velocities.shape(0) != n || velocities.shape(1) != kPredSteps ||
      velocities.shape(2) != 2) {
    throw InputError("velocities: expected shape (" + std::to_string(n) + ", " +
                     std::to_string(kPredSteps) + ", 2) for the scenario's " + std::to_string(n) +
                     " robots, got " + ShapeText(velocities));
  }
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(velocities);
  if (!v) throw InputError("velocities: expected an array of numbers");
  const auto a = v.unchecked<3>();
  PlanFile plan;
  plan.robots.resize(scenario.robots.size());
  for (py::ssize_t j = 0; j < n; ++j) {
    for (py::ssize_t t = 0; t < kPredSteps; ++t) {
      for (py::ssize_t c = 0; c < 2; ++c) {
        if (!std::isfinite(a(j, t, c))) {
          throw InputError("velocities[" + std::to_string(j) + ", " + std::to_string(t) + ", " +
                           std::to_string(c) + "]: not a finite number");
        }
      }
      plan.robots[j][t] = Eigen::Vector2d(a(j, t, 0), a(j, t, 1));
    }
  }
  return plan;
}

py::object JsonToPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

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

py::dict ExecutePlan(const Scenario& scenario, const py::array& velocities,
                     const std::string& out_dir, std::optional<uint64_t> seed,
                     std::optional<double> duration) {
  FixedPlanPlanner planner(PlanFromArray(velocities, scenario), "velocities");
  EpisodeConfig config;  // sage_run's defaults, so the numbers equal its --plan-file run's
  config.open_loop = true;
  config.seed = seed;
  if (duration) {
    if (!std::isfinite(*duration) || *duration <= 0.0) {
      throw InputError("duration: must be a positive number of seconds, got " +
                       FormatNumber(*duration));
    }
    config.duration = *duration;
  }
  config.provenance["plan"] = "numpy array (sage_harness.execute_plan)";
  EpisodeResult result;
  {
    // The episode is pure C++: other Python threads run meanwhile.
    py::gil_scoped_release release;
    result = RunEpisode(scenario, planner, config, out_dir);
  }
  py::dict out = PlanCheckArrays(result.plan_check);
  py::list robots;
  for (const RobotMetrics& m : result.robots) robots.append(JsonToPython(RobotMetricsJson(m)));
  out["robots"] = robots;
  out["failed"] = result.failed;
  out["failure"] = result.failure;
  out["sim_time"] = result.sim_time;
  out["out_dir"] = result.out_dir;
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
