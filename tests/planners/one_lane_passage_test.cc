// Turns in one-lane passages: of two robots coming through a door too narrow for both from
// opposite sides, the one with the right of way goes on and the other waits short of the mouth.
#include "sage_core/planners/one_lane_passage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sage_core/planners/social_force_planner.h"
#include "tests/planners/standing_robot.h"
#include "world/layout.h"

namespace sage {
namespace {

// A 0.2 m wall across x = 0 from y = -6 to 6 with a door of `door` metres centred on the x axis;
// robot 0 at x = -left heading for (8, 0), robot 1 at x = right heading for (-8, 0).
Observation Door(double door, double left, double right) {
  Observation obs;
  for (const double side : {-1.0, 1.0}) {
    Obstacle wall;
    const double piece = 0.5 * (6.0 - 0.5 * door);
    wall.half_extents = {0.1, piece};
    wall.center = {0.0, side * (0.5 * door + piece)};
    obs.obstacles.push_back(wall);
  }
  obs.robots = {StandingRobot({-left, 0.0}, {8.0, 0.0}), StandingRobot({right, 0.0}, {-8.0, 0.0})};
  return obs;
}

TEST(OneLanePassage, TheRobotFartherFromTheDoorWaitsShortOfItToItsRight) {
  const OneLanePassageRule rule;
  const auto give_way = PassageGiveWayPoints(Door(1.2, 2.0, 3.0), rule);
  ASSERT_EQ(give_way.size(), 2u);
  EXPECT_FALSE(give_way[0]) << "robot 0, nearer the door, goes on";
  ASSERT_TRUE(give_way[1]);
  // Robot 1 comes along -x: the one-lane stretch is the door itself (x in [-0.1, 0.1]: in front
  // of it some chord through a point opens to the floor), read every 0.1 m; it waits 1.5 m
  // short of it, 1.2 m to its right (+y, as it faces -x).
  EXPECT_NEAR(give_way[1]->x(), 0.1 + 1.5, 0.1 + 1e-9);
  EXPECT_NEAR(give_way[1]->y(), 1.2, 1e-9);

  const auto swapped = PassageGiveWayPoints(Door(1.2, 3.0, 2.0), rule);
  ASSERT_TRUE(swapped[0]);
  EXPECT_FALSE(swapped[1]);
  EXPECT_NEAR(swapped[0]->y(), -1.2, 1e-9) << "robot 0 faces +x: its right is -y";
}

TEST(OneLanePassage, OfTwoInsideTheDoorTheHigherIndexBacksOut) {
  const auto give_way = PassageGiveWayPoints(Door(1.2, 0.05, 0.05), OneLanePassageRule{});
  EXPECT_FALSE(give_way[0]);
  ASSERT_TRUE(give_way[1]);
  // Out of the door behind it (+x, to the wall's face at 0.1) and 1.5 m further.
  EXPECT_NEAR(give_way[1]->x(), 0.1 + 1.5, 0.1 + 1e-9);

  const auto at_the_mouth = PassageGiveWayPoints(Door(1.2, 0.3, 0.3), OneLanePassageRule{});
  EXPECT_FALSE(at_the_mouth[0]) << "equally near: the lower index goes";
  ASSERT_TRUE(at_the_mouth[1]);
  EXPECT_NEAR(at_the_mouth[1]->x(), 0.1 + 1.5, 0.1 + 1e-9);
}

TEST(OneLanePassage, NobodyWaitsWhereTwoCanPassOrBothGoTheSameWay) {
  const OneLanePassageRule rule;
  for (const auto& give_way : {PassageGiveWayPoints(Door(3.0, 2.0, 3.0), rule),
                               PassageGiveWayPoints(Door(0.0, 2.0, 3.0), rule)}) {
    EXPECT_FALSE(give_way[0]);
    EXPECT_FALSE(give_way[1]);
  }
  Observation same_way = Door(1.2, 2.0, 3.0);
  same_way.robots[1] = StandingRobot({-3.0, 0.0}, {8.0, 0.0});  // behind robot 0, through the door too
  for (const auto& g : PassageGiveWayPoints(same_way, rule)) EXPECT_FALSE(g);

  OneLanePassageRule off;
  off.width = 0.0;
  for (const auto& g : PassageGiveWayPoints(Door(1.2, 2.0, 3.0), off)) EXPECT_FALSE(g);
}

TEST(OneLanePassage, AGiveWayPointKeepsClearOfTheWalls) {
  // A door in the middle of a 2.4 m wide hall along x: no room 1.2 m aside, so the robot waits
  // on its course (or as far aside as the walls leave).
  Observation obs = Door(1.2, 2.0, 3.0);
  for (const double side : {-1.0, 1.0}) {
    Obstacle wall;
    wall.half_extents = {10.0, 0.1};
    wall.center = {0.0, side * 1.3};
    obs.obstacles.push_back(wall);
  }
  const OneLanePassageRule rule;
  const auto give_way = PassageGiveWayPoints(obs, rule);
  ASSERT_TRUE(give_way[1]);
  EXPECT_GE(Clearance(obs.obstacles, *give_way[1]), rule.clearance);
  EXPECT_LT(give_way[1]->y(), 1.2);
}

TEST(OneLanePassage, SocialForceWaitsAtTheGiveWayPointAndTheOtherGoesThrough) {
  const Observation obs = Door(1.2, 2.0, 3.0);
  const PlanSet plans = SocialForcePlanner(SocialForcePlannerOptions{}).Plan(obs, 0);
  const auto path0 = IntegratePositions(obs.robots[0].position, plans.chosen[0]);
  const auto path1 = IntegratePositions(obs.robots[1].position, plans.chosen[1]);
  EXPECT_GT(path0.back().x(), 0.5) << "robot 0 goes through the door within the horizon";
  const Eigen::Vector2d wait = *PassageGiveWayPoints(obs, OneLanePassageRule{})[1];
  // Near it: robot 0 coming out of the door pushes it 0.3 m further aside.
  EXPECT_LT((path1.back() - wait).norm(), 0.5) << "robot 1 ends its plan by its give-way point";
  for (const Eigen::Vector2d& p : path1) EXPECT_GT(p.x(), 1.0) << "and never nears the door";

  SocialForcePlannerOptions without;
  without.passage.width = 0.0;
  const PlanSet pushing = SocialForcePlanner(without).Plan(obs, 0);
  const auto pushed = IntegratePositions(obs.robots[1].position, pushing.chosen[1]);
  EXPECT_LT(pushed.back().x(), 1.0) << "without the rule robot 1 heads into the door";
}

TEST(OneLanePassage, BadValuesAreRefusedNamingTheField) {
  for (const double bad : {-1.0, std::nan(""), 1e3}) {
    OneLanePassageRule rule;
    rule.hold_back = bad;
    try {
      rule.Validate("SocialForcePlanner: ");
      FAIL() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("SocialForcePlanner: passage_hold_back: ", 0), 0u)
          << e.what();
    }
  }
  SocialForcePlannerOptions options;
  options.passage.width = -2.0;
  EXPECT_THROW(SocialForcePlanner{options}, std::invalid_argument);
}

}  // namespace
}  // namespace sage
