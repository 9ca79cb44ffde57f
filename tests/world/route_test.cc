// Routes over the layouts: straight where the goal is in sight, through the gap of the bottleneck
// and the door of the doorway with the robot's clearance kept, none through a gap too narrow,
// and the local goal at the lookahead along the route.
#include "world/route.h"

#include <gtest/gtest.h>

#include <random>

#include "world/scenario_routes.h"

namespace sage {
namespace {

Layout LayoutOf(LayoutType type, double passage_width = 0.0) {
  LayoutSpec spec;
  spec.type = type;
  spec.passage_width = passage_width;
  return MakeLayout(spec);
}

RoutePlannerOptions Options() {
  RoutePlannerOptions options;
  options.clearance = RouteClearance();
  return options;
}

// The smallest clearance along the route's segments (sampled every 2 cm).
double MinClearance(const Layout& layout, const Route& route) {
  double least = 1e9;
  for (size_t i = 1; i < route.points.size(); ++i) {
    const Eigen::Vector2d a = route.points[i - 1], b = route.points[i];
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.02));
    for (int k = 0; k <= n; ++k) least = std::min(least, layout.Clearance(a + (b - a) * k / n));
  }
  return least;
}

TEST(RouteTest, AGoalInSightIsAStraightLine) {
  const Layout open = LayoutOf(LayoutType::kOpen);
  const auto route = PlanRoute(open, {-5, -1}, {5, 2}, Options());
  ASSERT_TRUE(route);
  ASSERT_EQ(route->points.size(), 2u);
  EXPECT_EQ(route->points.front(), Eigen::Vector2d(-5, -1));
  EXPECT_EQ(route->points.back(), Eigen::Vector2d(5, 2));
  EXPECT_NEAR(route->Length(), std::hypot(10.0, 3.0), 1e-12);
}

TEST(RouteTest, BottleneckAndDoorwayRoutesPassTheGapKeepingTheClearance) {
  for (const LayoutType type : {LayoutType::kBottleneck, LayoutType::kDoorway}) {
    const Layout layout = LayoutOf(type);
    // Below the gap to above it: the divider blocks the straight line.
    const Eigen::Vector2d start(-7, -4), goal(7, 3);
    const auto route = PlanRoute(layout, start, goal, Options());
    ASSERT_TRUE(route) << LayoutName(type);
    EXPECT_GE(route->points.size(), 3u) << "the straight line is blocked by the divider";
    EXPECT_GE(MinClearance(layout, *route), RouteClearance() - 1e-6) << LayoutName(type);
    // It crosses x = 0 inside the gap, and not by much of a detour.
    bool crossed = false;
    for (size_t i = 1; i < route->points.size(); ++i) {
      const Eigen::Vector2d a = route->points[i - 1], b = route->points[i];
      if (a.x() < 0 && b.x() >= 0) {
        const double y = a.y() + (b.y() - a.y()) * (-a.x()) / (b.x() - a.x());
        EXPECT_LT(std::abs(y), 0.5 * layout.spec.passage_width) << LayoutName(type);
        crossed = true;
      }
    }
    EXPECT_TRUE(crossed);
    EXPECT_LT(route->Length(), 1.05 * (start.norm() + goal.norm()));
    // Deterministic.
    const auto again = PlanRoute(layout, start, goal, Options());
    ASSERT_TRUE(again);
    EXPECT_EQ(again->points, route->points);
  }
}

// A route planned on a prebuilt grid (the entities' detours) is the route planned without one,
// point for point; a grid of another resolution is not used.
TEST(RouteTest, APrebuiltGridGivesTheSameRoutes) {
  std::mt19937_64 rng(5);
  for (const LayoutType type : {LayoutType::kBottleneck, LayoutType::kDoorway,
                                LayoutType::kIntersection, LayoutType::kRoundabout}) {
    const Layout layout = LayoutOf(type);
    RoutePlannerOptions options;
    options.clearance = 0.4;
    options.resolution = 0.2;
    const RouteGrid grid(layout, options.resolution);
    const RouteGrid other(layout, 0.3);
    std::uniform_real_distribution<double> ux(layout.min_corner.x(), layout.max_corner.x());
    std::uniform_real_distribution<double> uy(layout.min_corner.y(), layout.max_corner.y());
    int detours = 0;
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
      const std::optional<Route> plain = PlanRoute(layout, a, b, options);
      for (const RouteGrid* g : {&grid, &other}) {
        const std::optional<Route> cached = PlanRoute(layout, a, b, options, g);
        ASSERT_EQ(plain.has_value(), cached.has_value()) << LayoutName(type) << " " << i;
        if (plain) {
          EXPECT_EQ(plain->points, cached->points) << LayoutName(type) << " " << i;
        }
      }
      detours += plain && plain->points.size() > 2 ? 1 : 0;
    }
    EXPECT_GT(detours, 0) << LayoutName(type) << ": no pair needed the grid";
  }
}

TEST(RouteTest, AGapNarrowerThanTheRobotHasNoRoute) {
  // A 0.8 m gap leaves 0.4 m either side of its centre: less than the 0.49 m clearance.
  const Layout layout = LayoutOf(LayoutType::kBottleneck, 0.8);
  EXPECT_FALSE(PlanRoute(layout, {-7, -2}, {7, 2}, Options()));
}

TEST(RouteTest, TheLocalGoalIsTheLookaheadAlongTheRoute) {
  Route route{{{0, 0}, {4, 0}, {4, 4}}};  // an L, 8 m long
  // From the start: 4.8 m along is 0.8 m up the second leg.
  EXPECT_TRUE(LocalGoal(route, {0, 0}, 4.8).isApprox(Eigen::Vector2d(4, 0.8)));
  // Beside the route: measured from the nearest route point (1, 0).
  EXPECT_TRUE(LocalGoal(route, {1, -0.5}, 2.0).isApprox(Eigen::Vector2d(3, 0)));
  // Less than the lookahead left: the goal.
  EXPECT_EQ(LocalGoal(route, {4, 3}, 4.8), Eigen::Vector2d(4, 4));
  EXPECT_DOUBLE_EQ(LocalGoalLookahead(1.0), 4.8);
}

TEST(RouteTest, WithTheLayoutTheLocalGoalStaysInSight) {
  // Straight through the bottleneck's gap; a robot pushed against the divider below the gap
  // would see its lookahead point through the wall, so it steers for the gap's mouth instead.
  const Layout layout = LayoutOf(LayoutType::kBottleneck);
  const Route route{{{-7, 0}, {7, 0}}};
  const Eigen::Vector2d pushed(-0.6, -2.0);
  const Eigen::Vector2d blind = LocalGoal(route, pushed, 4.8);
  EXPECT_TRUE(blind.isApprox(Eigen::Vector2d(4.2, 0)));
  const Eigen::Vector2d seen = LocalGoal(route, pushed, 4.8, &layout, RouteClearance());
  EXPECT_LT(seen.x(), blind.x());
  EXPECT_GE(seen.x(), -0.6);  // still ahead of the robot's projection onto the route
  EXPECT_EQ(seen.y(), 0.0);
  // On the route in the open, nothing changes.
  EXPECT_TRUE(LocalGoal(route, {-7, 0}, 4.8, &layout, RouteClearance())
                  .isApprox(LocalGoal(route, {-7, 0}, 4.8)));
}

TEST(ScenarioRoutesTest, WaypointsAreTheRouteAndAnUnreachableGoalNamesTheRobot) {
  Scenario s;
  s.name = "gap";
  s.layout.type = LayoutType::kBottleneck;
  RobotSpec robot;
  robot.name = "r0";
  robot.start = {-7, -2};
  robot.goal = {7, 2};
  robot.waypoints = {{-1, 0}, {1, 0}};
  s.robots.push_back(robot);
  const std::vector<Route> routes = ScenarioRoutes(s, MakeLayout(s.layout));
  ASSERT_EQ(routes.size(), 1u);
  EXPECT_EQ(routes[0].points.size(), 4u);
  EXPECT_EQ(routes[0].points[1], Eigen::Vector2d(-1, 0));

  s.robots[0].waypoints.clear();
  s.layout.passage_width = 0.8;
  try {
    ScenarioRoutes(s, MakeLayout(s.layout));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "scenario 'gap': robots[0] (r0): no route from (-7, -2) to the goal (7, 2) keeps "
              "0.490512 m from the walls");
  }
}

}  // namespace
}  // namespace sage
