#include "world/scenario_routes.h"

#include "common/number_format.h"
#include "world/roles.h"

namespace sage {
namespace {

std::string Point(const Eigen::Vector2d& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ")";
}

}  // namespace

double RouteClearance() {
  const RoleTraits& robot = TraitsOf(Role::kRobot);
  return CircumscribedRadius(robot.length, robot.width) + 0.1;
}

std::vector<Route> ScenarioRoutes(const Scenario& scenario, const Layout& layout) {
  RoutePlannerOptions options;
  options.clearance = RouteClearance();
  std::vector<Route> routes;
  for (size_t j = 0; j < scenario.robots.size(); ++j) {
    const RobotSpec& robot = scenario.robots[j];
    if (!robot.waypoints.empty()) {
      Route route;
      route.points.push_back(robot.start);
      route.points.insert(route.points.end(), robot.waypoints.begin(), robot.waypoints.end());
      route.points.push_back(robot.goal);
      routes.push_back(route);
      continue;
    }
    std::optional<Route> route = PlanRoute(layout, robot.start, robot.goal, options);
    if (!route) {
      throw ScenarioError("scenario '" + scenario.name + "': robots[" + std::to_string(j) + "] (" +
                          robot.name + "): no route from " + Point(robot.start) + " to the goal " +
                          Point(robot.goal) + " keeps " + FormatNumber(options.clearance) +
                          " m from the walls");
    }
    routes.push_back(*route);
  }
  return routes;
}

}  // namespace sage
