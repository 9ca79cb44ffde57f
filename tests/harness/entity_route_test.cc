// Simulated entities walk round walls: one pushed to the wrong side of the bottleneck's dividing
// wall (as a crowd in the gap does) walks back through the gap to its waypoint instead of
// pressing into the wall; the entity driver on its own, without physics or robots.
#include <gtest/gtest.h>

#include "harness/entity_driver.h"
#include "world/layout.h"
#include "world/scenario.h"

namespace sage {
namespace {

Scenario BottleneckWalker(const Eigen::Vector2d& start, const Eigen::Vector2d& waypoint) {
  Scenario s;
  s.layout.type = LayoutType::kBottleneck;
  s.layout.size = {20.0, 12.0};
  s.layout.passage_width = 1.6;
  EntitySpec e;
  e.name = "walker";
  e.role = Role::kPha;
  SocialForceBehaviour b;
  b.start = start;
  b.waypoints = {waypoint};
  e.behaviour = b;
  s.entities = {e};
  return s;
}

TEST(EntityRouteTest, AWalkerOnTheWrongSideOfTheWallGoesRoundThroughTheGap) {
  // Just right of the wall below the 1.6 m gap, its waypoint just left of it: the straight line
  // crosses the wall 0.3 m below the gap's edge.
  const Eigen::Vector2d start(0.9, -1.6), waypoint(-1.2, -1.2);
  const Scenario s = BottleneckWalker(start, waypoint);
  const Layout layout = MakeLayout(s.layout);
  ASSERT_TRUE(layout.IsFree(start, 0.36));
  ASSERT_TRUE(layout.IsFree(waypoint, 0.36));
  EntityDriver driver(s, layout, EntityMotionMode::kScenario);
  double closest_wall = 1e9;
  Eigen::Vector2d position = start;
  for (int tick = 1; tick <= 1000; ++tick) {  // 20 s at the harness's 50 Hz
    driver.Update(0.02 * tick, {}, {});
    position = driver.states()[0].position;
    closest_wall = std::min(closest_wall, layout.Clearance(position));
  }
  EXPECT_LT((position - waypoint).norm(), 0.5) << position.transpose();
  // Its body (0.25 m) never entered a wall on the way round.
  EXPECT_GT(closest_wall, 0.25) << closest_wall;
}

}  // namespace
}  // namespace sage
