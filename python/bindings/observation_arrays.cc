#include "python/bindings/observation_arrays.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

namespace sage::python {
namespace {

namespace py = pybind11;

using Points = py::array_t<double>;

template <typename Agent, typename Get>
Points PointArray(const std::vector<Agent>& agents, Get get) {
  Points out({static_cast<py::ssize_t>(agents.size()), py::ssize_t{2}});
  auto a = out.template mutable_unchecked<2>();
  for (size_t i = 0; i < agents.size(); ++i) {
    const Eigen::Vector2d p = get(agents[i]);
    a(i, 0) = p.x();
    a(i, 1) = p.y();
  }
  return out;
}

template <typename Agent>
std::pair<Points, py::array_t<bool>> HistoryArrays(const std::vector<Agent>& agents) {
  const auto n = static_cast<py::ssize_t>(agents.size());
  Points history({n, py::ssize_t{kObsSteps}, py::ssize_t{2}});
  py::array_t<bool> valid({n, py::ssize_t{kObsSteps}});
  auto h = history.template mutable_unchecked<3>();
  auto v = valid.template mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t t = 0; t < kObsSteps; ++t) {
      h(i, t, 0) = agents[i].history[t].x();
      h(i, t, 1) = agents[i].history[t].y();
      v(i, t) = agents[i].valid[t];
    }
  }
  return {history, valid};
}

}  // namespace

const char* ObservationDoc() {
  return R"(The observation is a dict (world frame, metres, seconds, radians):
  time: float, scenario time of the planning instant
  profile: dict of the safety profile (name, d_safe, v_max, d_goal, v_lat_max, omega_max, ...)
  robots: dict of arrays over the N_r robots, in scenario order:
    position [N_r, 2], velocity [N_r, 2] (m/s, from the last two observed positions),
    heading [N_r], goal [N_r, 2] (final goal), local_goal [N_r, 2] (the route point to steer
    for now; the final goal where no route is known), geometry [N_r, 2] (length, width),
    history [N_r, 8, 2] (index 7 is now, 0 is 2.8 s ago, 0.4 s apart),
    history_valid [N_r, 8] bool, current_plan [N_r, 12, 2] (where the plan being executed puts
    each robot at t = 1..12; NaN before its first plan)
  entities: dict of arrays over the N_e entities: role [N_e] int (0 PHA pedestrian, 1 HNAA
    rider, 2 SSAA vehicle), geometry [N_e, 2], history [N_e, 8, 2], history_valid [N_e, 8] bool,
    position [N_e, 2] (history[:, 7])
  obstacles: dict of arrays over the N_o static obstacles (the arena walls first): shape [N_o]
    int (0 box, 1 cylinder), center [N_o, 2], half_extents [N_o, 2] (boxes), yaw [N_o] (boxes),
    radius [N_o] (cylinders))";
}

py::dict ObservationToPython(const Observation& obs) {
  py::dict profile;
  profile["name"] = obs.profile.name;
  profile["d_safe"] = obs.profile.d_safe;
  profile["v_max"] = obs.profile.v_max;
  profile["d_goal"] = obs.profile.d_goal;
  profile["v_lat_max"] = obs.profile.v_lat_max;
  profile["omega_max"] = obs.profile.omega_max;
  profile["personal_radius"] = obs.profile.personal_radius;
  profile["w_r2r"] = obs.profile.w_r2r;

  const auto n = static_cast<py::ssize_t>(obs.robots.size());
  py::dict robots;
  robots["position"] = PointArray(obs.robots, [](const RobotObservation& r) { return r.position; });
  robots["velocity"] = PointArray(obs.robots, [](const RobotObservation& r) { return r.velocity; });
  robots["goal"] = PointArray(obs.robots, [](const RobotObservation& r) { return r.goal; });
  robots["local_goal"] =
      PointArray(obs.robots, [](const RobotObservation& r) { return r.LocalOrFinalGoal(); });
  robots["geometry"] = PointArray(obs.robots, [](const RobotObservation& r) { return r.geometry; });
  py::array_t<double> heading(n);
  py::array_t<double> current_plan({n, py::ssize_t{kPredSteps}, py::ssize_t{2}});
  auto hd = heading.mutable_unchecked<1>();
  auto cp = current_plan.mutable_unchecked<3>();
  for (py::ssize_t j = 0; j < n; ++j) {
    const RobotObservation& r = obs.robots[j];
    hd(j) = r.heading;
    for (py::ssize_t t = 0; t < kPredSteps; ++t) {
      const bool has = static_cast<size_t>(t) < r.current_plan.size();
      cp(j, t, 0) = has ? r.current_plan[t].x() : std::nan("");
      cp(j, t, 1) = has ? r.current_plan[t].y() : std::nan("");
    }
  }
  robots["heading"] = heading;
  robots["current_plan"] = current_plan;
  auto [robot_history, robot_valid] = HistoryArrays(obs.robots);
  robots["history"] = robot_history;
  robots["history_valid"] = robot_valid;

  py::dict entities;
  const auto m = static_cast<py::ssize_t>(obs.entities.size());
  py::array_t<int> role(m);
  auto ro = role.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < m; ++i) ro(i) = static_cast<int>(obs.entities[i].role);
  entities["role"] = role;
  entities["geometry"] =
      PointArray(obs.entities, [](const EntityObservation& e) { return e.geometry; });
  entities["position"] =
      PointArray(obs.entities, [](const EntityObservation& e) { return e.position(); });
  auto [entity_history, entity_valid] = HistoryArrays(obs.entities);
  entities["history"] = entity_history;
  entities["history_valid"] = entity_valid;

  py::dict obstacles;
  const auto k = static_cast<py::ssize_t>(obs.obstacles.size());
  py::array_t<int> shape(k);
  py::array_t<double> yaw(k), radius(k);
  auto sh = shape.mutable_unchecked<1>();
  auto yw = yaw.mutable_unchecked<1>();
  auto rd = radius.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < k; ++i) {
    const Obstacle& o = obs.obstacles[i];
    sh(i) = o.shape == Obstacle::Shape::kCylinder ? 1 : 0;
    yw(i) = o.yaw;
    rd(i) = o.radius;
  }
  obstacles["shape"] = shape;
  obstacles["center"] = PointArray(obs.obstacles, [](const Obstacle& o) { return o.center; });
  obstacles["half_extents"] =
      PointArray(obs.obstacles, [](const Obstacle& o) { return o.half_extents; });
  obstacles["yaw"] = yaw;
  obstacles["radius"] = radius;

  py::dict out;
  out["time"] = obs.time;
  out["profile"] = profile;
  out["robots"] = robots;
  out["entities"] = entities;
  out["obstacles"] = obstacles;
  return out;
}

}  // namespace sage::python
