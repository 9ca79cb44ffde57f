// The route of every robot of a scenario: its explicit waypoints, or one planned over the
// layout for the robot's footprint. An unreachable goal is a one-line error naming the robot.
#pragma once

#include <vector>

#include "world/route.h"
#include "world/scenario.h"

namespace sage {

// The cruise speed of the local-goal lookahead (m/s): what the planners' baselines cruise at.
inline constexpr double kRouteCruiseSpeed = 1.0;

// The clearance routes keep: the robot's circumscribed radius plus 0.1 m.
double RouteClearance();

// Routes[j] for scenario.robots[j]: start, waypoints, goal when the scenario gives waypoints,
// else PlanRoute over `layout`. Throws ScenarioError "scenario '<name>': robots[j] (<robot>):
// no route from (x, y) to the goal (x, y) keeps <c> m from the walls".
std::vector<Route> ScenarioRoutes(const Scenario& scenario, const Layout& layout);

}  // namespace sage
