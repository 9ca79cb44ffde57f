#include "python/bindings/scenario_bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>

#include "mjcf/scene_builder.h"
#include "python/bindings/observation_arrays.h"
#include "world/scenario.h"

namespace sage::python {
namespace {

namespace py = pybind11;

// [N_r, 2] float64 of one point per robot.
py::array_t<double> RobotPoints(const Scenario& s, Eigen::Vector2d RobotSpec::*point) {
  py::array_t<double> out({static_cast<py::ssize_t>(s.robots.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t j = 0; j < s.robots.size(); ++j) {
    const Eigen::Vector2d& p = s.robots[j].*point;
    a(j, 0) = p.x();
    a(j, 1) = p.y();
  }
  return out;
}

}  // namespace

void BindScenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                       "A validated scenario (world/SCENARIO.md): layout, robots, entities, "
                       "profile. Build one with load_scenario, parse_scenario or "
                       "scenario_from_dict.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("duration", &Scenario::duration, "longest episode, s")
      .def_property_readonly("num_robots", [](const Scenario& s) { return s.robots.size(); })
      .def_property_readonly("num_entities", [](const Scenario& s) { return s.entities.size(); })
      .def_property_readonly(
          "layout", [](const Scenario& s) { return std::string(LayoutName(s.layout.type)); })
      .def_property_readonly("robot_names",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const RobotSpec& r : s.robots) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly(
          "starts", [](const Scenario& s) { return RobotPoints(s, &RobotSpec::start); },
          "robot start positions, float64 [N_r, 2], m")
      .def_property_readonly(
          "goals", [](const Scenario& s) { return RobotPoints(s, &RobotSpec::goal); },
          "robot goals, float64 [N_r, 2], m")
      .def_property_readonly(
          "start_yaws",
          [](const Scenario& s) {
            py::array_t<double> out(static_cast<py::ssize_t>(s.robots.size()));
            auto a = out.mutable_unchecked<1>();
            for (size_t j = 0; j < s.robots.size(); ++j) a(j) = s.robots[j].yaw;
            return out;
          },
          "robot start headings, float64 [N_r], rad")
      .def_property_readonly(
          "obstacles",
          [](const Scenario& s) -> py::object {
            Observation walls;
            walls.obstacles = MakeLayout(s.layout).obstacles;
            const py::dict observation = ObservationToPython(walls);
            return observation["obstacles"];
          },
          "the layout's static obstacles as in an observation: shape [N_o] (0 box, 1 cylinder), "
          "center [N_o, 2], half_extents [N_o, 2], yaw [N_o], radius [N_o]")
      .def("to_json", &ScenarioToJson, "the scenario as sage-scenario/1 JSON text")
      .def("__repr__", [](const Scenario& s) {
        return "<sage_harness.Scenario '" + s.name +
               "': " + std::string(LayoutName(s.layout.type)) + ", " +
               std::to_string(s.robots.size()) + " robots, " + std::to_string(s.entities.size()) +
               " entities>";
      });

  m.def("load_scenario", &LoadScenario, py::arg("path"),
        "Loads and validates a scenario file; bad input raises InputError naming file and field.");
  m.def("parse_scenario", &ParseScenario, py::arg("json_text"), py::arg("source") = "<string>",
        "Parses and validates scenario JSON text; `source` names it in errors.");
  m.def(
      "build_mjcf", [](const Scenario& s) { return BuildSceneMjcf(s); }, py::arg("scenario"),
      "The MuJoCo MJCF (XML text) of the scenario's scene, as sage_build_scene writes it.");
}

}  // namespace sage::python
