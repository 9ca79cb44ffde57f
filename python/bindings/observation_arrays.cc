#include "python/bindings/observation_arrays.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "python/bindings/plan_arrays.h"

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

using Floats = py::array_t<double, py::array::c_style | py::array::forcecast>;

// group[key] as a float array of `shape` (-1: any length, fixed by the first such array in
// `n`), every value finite.
Floats FloatArray(const py::dict& group, const std::string& prefix, const char* key,
                  std::vector<py::ssize_t> shape, py::ssize_t& n) {
  const std::string name = prefix + key;
  if (!group.contains(key)) throw InputError(name + ": missing");
  const py::array any = py::array::ensure(group[key]);
  const Floats a = any ? Floats::ensure(any) : Floats();
  if (!a) throw InputError(name + ": expected an array of numbers");
  for (py::ssize_t& d : shape) {
    if (d < 0 && n >= 0) d = n;
  }
  bool match = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t i = 0; match && i < shape.size(); ++i) {
    match = shape[i] < 0 || a.shape(i) == shape[i];
  }
  if (!match) {
    std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
    throw InputError(name + ": expected shape " + ShapeText(shape) + ", got " + ShapeText(got));
  }
  if (n < 0 && a.ndim() > 0) n = a.shape(0);
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(data[i]))
      throw InputError(name + ": not finite at flat index " + std::to_string(i));
  }
  return a;
}

py::dict Group(const py::dict& observation, const char* key, bool required) {
  if (!observation.contains(key)) {
    if (required) throw InputError(std::string("observation.") + key + ": missing");
    return py::dict();
  }
  const py::object group = observation[key];
  if (!py::isinstance<py::dict>(group)) {
    throw InputError(std::string("observation.") + key + ": expected a dict of arrays");
  }
  return group.cast<py::dict>();
}

template <typename Agent>
void ReadHistories(const py::dict& group, const std::string& prefix, py::ssize_t& n,
                   std::vector<Agent>& agents) {
  const Floats history = FloatArray(group, prefix, "history", {-1, kObsSteps, 2}, n);
  agents.resize(static_cast<size_t>(n));
  const py::object mask_object =
      group.contains("history_valid") ? py::object(group["history_valid"]) : py::object(py::none());
  if (mask_object.is_none()) throw InputError(prefix + "history_valid: missing");
  const auto mask =
      py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask_object);
  if (!mask || mask.ndim() != 2 || mask.shape(0) != n || mask.shape(1) != kObsSteps) {
    throw InputError(prefix + "history_valid: expected a bool array of shape " +
                     ShapeText({n, kObsSteps}));
  }
  const auto h = history.unchecked<3>();
  const auto m = mask.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t t = 0; t < kObsSteps; ++t) {
      agents[i].history[t] = Eigen::Vector2d(h(i, t, 0), h(i, t, 1));
      agents[i].valid[t] = m(i, t);
    }
  }
}

Eigen::Vector2d Row(const Floats& a, py::ssize_t i) {
  const auto v = a.unchecked<2>();
  return Eigen::Vector2d(v(i, 0), v(i, 1));
}

}  // namespace

Observation ObservationFromPython(const py::dict& dict) {
  Observation obs;
  if (dict.contains("time")) obs.time = dict["time"].cast<double>();
  if (dict.contains("profile")) {
    const py::dict p = Group(dict, "profile", true);
    SafetyProfile& s = obs.profile;
    if (p.contains("name")) s.name = p["name"].cast<std::string>();
    for (const auto& [key, field] : {std::pair<const char*, double*>{"d_safe", &s.d_safe},
                                     {"v_max", &s.v_max},
                                     {"d_goal", &s.d_goal},
                                     {"v_lat_max", &s.v_lat_max},
                                     {"omega_max", &s.omega_max},
                                     {"personal_radius", &s.personal_radius},
                                     {"w_r2r", &s.w_r2r}}) {
      if (!p.contains(key)) continue;
      *field = p[key].cast<double>();
      if (!std::isfinite(*field)) {
        throw InputError(std::string("observation.profile.") + key + ": not finite");
      }
    }
  }

  const py::dict robots = Group(dict, "robots", true);
  const std::string rp = "observation.robots.";
  py::ssize_t n = -1;
  ReadHistories(robots, rp, n, obs.robots);
  const Floats position = FloatArray(robots, rp, "position", {-1, 2}, n);
  const Floats goal = FloatArray(robots, rp, "goal", {-1, 2}, n);
  for (py::ssize_t j = 0; j < n; ++j) {
    RobotObservation& r = obs.robots[j];
    r.id = static_cast<int>(j);
    r.position = Row(position, j);
    r.goal = Row(goal, j);
  }
  if (robots.contains("velocity")) {
    const Floats velocity = FloatArray(robots, rp, "velocity", {-1, 2}, n);
    for (py::ssize_t j = 0; j < n; ++j) obs.robots[j].velocity = Row(velocity, j);
  }
  if (robots.contains("local_goal")) {
    const Floats local = FloatArray(robots, rp, "local_goal", {-1, 2}, n);
    for (py::ssize_t j = 0; j < n; ++j) obs.robots[j].local_goal = Row(local, j);
  }
  if (robots.contains("geometry")) {
    const Floats geometry = FloatArray(robots, rp, "geometry", {-1, 2}, n);
    for (py::ssize_t j = 0; j < n; ++j) obs.robots[j].geometry = Row(geometry, j);
  }
  if (robots.contains("heading")) {
    const Floats heading = FloatArray(robots, rp, "heading", {-1}, n);
    for (py::ssize_t j = 0; j < n; ++j) obs.robots[j].heading = heading.at(j);
  }
  if (robots.contains("current_plan")) {
    // NaN marks "no plan yet", so it is read without the finiteness check.
    const auto plan = Floats::ensure(robots["current_plan"]);
    if (!plan || plan.ndim() != 3 || plan.shape(0) != n || plan.shape(1) != kPredSteps ||
        plan.shape(2) != 2) {
      throw InputError(rp + "current_plan: expected shape " + ShapeText({n, kPredSteps, 2}));
    }
    const auto c = plan.unchecked<3>();
    for (py::ssize_t j = 0; j < n; ++j) {
      if (!std::isfinite(c(j, 0, 0))) continue;
      for (py::ssize_t t = 0; t < kPredSteps; ++t) {
        obs.robots[j].current_plan.emplace_back(c(j, t, 0), c(j, t, 1));
      }
    }
  }

  const py::dict entities = Group(dict, "entities", false);
  if (entities.size() > 0) {
    const std::string ep = "observation.entities.";
    py::ssize_t m = -1;
    ReadHistories(entities, ep, m, obs.entities);
    const Floats geometry = FloatArray(entities, ep, "geometry", {-1, 2}, m);
    const Floats role = FloatArray(entities, ep, "role", {-1}, m);
    for (py::ssize_t i = 0; i < m; ++i) {
      const double code = role.at(i);
      if (code != 0.0 && code != 1.0 && code != 2.0) {
        throw InputError(ep + "role[" + std::to_string(i) +
                         "]: expected 0 (PHA), 1 (HNAA) or 2 (SSAA)");
      }
      obs.entities[i].id = static_cast<int>(i);
      obs.entities[i].role = static_cast<Role>(static_cast<int>(code));
      obs.entities[i].geometry = Row(geometry, i);
    }
  }

  const py::dict obstacles = Group(dict, "obstacles", false);
  if (obstacles.size() > 0) {
    const std::string op = "observation.obstacles.";
    py::ssize_t k = -1;
    const Floats center = FloatArray(obstacles, op, "center", {-1, 2}, k);
    const Floats shape = FloatArray(obstacles, op, "shape", {-1}, k);
    const Floats half = FloatArray(obstacles, op, "half_extents", {-1, 2}, k);
    const Floats yaw = FloatArray(obstacles, op, "yaw", {-1}, k);
    const Floats radius = FloatArray(obstacles, op, "radius", {-1}, k);
    obs.obstacles.resize(static_cast<size_t>(k));
    for (py::ssize_t i = 0; i < k; ++i) {
      Obstacle& o = obs.obstacles[i];
      o.shape = shape.at(i) == 1.0 ? Obstacle::Shape::kCylinder : Obstacle::Shape::kBox;
      o.center = Row(center, i);
      o.half_extents = Row(half, i);
      o.yaw = yaw.at(i);
      o.radius = radius.at(i);
    }
  }
  return obs;
}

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
