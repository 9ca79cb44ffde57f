// The Social Force planner's robot-robot yielding: of two stalled robots face to face in a
// passage too narrow for both, the higher index backs off; on open floor neither does.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sage_core/planners/social_force_planner.h"
#include "tests/planners/standing_robot.h"

namespace sage {
namespace {

// Two robots standing 1.6 m apart on the x axis, each with its goal 8 m beyond the other; with
// `door_width` > 0 a wall across x = 0 with a door of that width centred on the axis.
Observation FaceToFace(double door_width) {
  Observation obs;
  if (door_width > 0.0) {
    for (double side : {-1.0, 1.0}) {
      Obstacle wall;
      wall.half_extents = {0.1, 2.5};
      wall.center = {0.0, side * (0.5 * door_width + 2.5)};
      obs.obstacles.push_back(wall);
    }
  }
  obs.robots = {StandingRobot({-0.8, 0.0}, {8.0, 0.0}), StandingRobot({0.8, 0.0}, {-8.0, 0.0})};
  return obs;
}

// Yielding alone (it is off by default), without the turns in one-lane passages that would
// otherwise keep the two robots out of each other's way (one_lane_passage_test.cc).
SocialForcePlannerOptions WithoutTurns() {
  SocialForcePlannerOptions options;
  options.passage.width = 0.0;
  return options;
}

SocialForcePlannerOptions Yielding() {
  SocialForcePlannerOptions options = WithoutTurns();
  options.yield_range = 2.0;
  return options;
}

// Where robot r's plan takes it along x over the horizon.
double PlannedDisplacementX(const Observation& obs, const PlanSet& plans, size_t r) {
  return IntegratePositions(obs.robots[r].position, plans.chosen[r]).back().x() -
         obs.robots[r].position.x();
}

TEST(SocialForceYield, InADoorTheHigherIndexBacksOffAndTheOtherGoesThrough) {
  const Observation obs = FaceToFace(1.2);
  const PlanSet plans = SocialForcePlanner(Yielding()).Plan(obs, 0);
  EXPECT_GT(PlannedDisplacementX(obs, plans, 1), 0.5) << "robot 1 backs away from robot 0";
  EXPECT_GT(PlannedDisplacementX(obs, plans, 0), 0.5) << "robot 0 heads through the door";

  const PlanSet stuck = SocialForcePlanner(WithoutTurns()).Plan(obs, 0);
  EXPECT_LT(PlannedDisplacementX(obs, stuck, 1), 0.0) << "without yielding it pushes on";
}

TEST(SocialForceYield, OnOpenFloorNeitherBacksOff) {
  for (const double door : {0.0, 3.0}) {  // no wall; a door wide enough for both
    SCOPED_TRACE(door);
    const Observation obs = FaceToFace(door);
    const PlanSet plans = SocialForcePlanner(Yielding()).Plan(obs, 0);
    EXPECT_LT(PlannedDisplacementX(obs, plans, 1), 0.0) << "robot 1 keeps heading for its goal";

    SocialForcePlannerOptions anywhere = Yielding();
    anywhere.yield_passage_width = 0.0;
    const PlanSet yielding = SocialForcePlanner(anywhere).Plan(obs, 0);
    EXPECT_GT(PlannedDisplacementX(obs, yielding, 1), 0.5) << "without the passage test it yields";
  }
}

TEST(SocialForceYield, RejectsABadPassageWidth) {
  for (const double bad : {-0.5, 25.0, std::nan("")}) {
    SocialForcePlannerOptions o;
    o.yield_passage_width = bad;
    try {
      SocialForcePlanner planner(o);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("yield_passage_width"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sage
