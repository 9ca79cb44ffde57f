// The baseline planners' stall test and deadlock breakers: when a robot counts as stalled, and
// that a stalled robot edges towards a pedestrian standing in its way where a moving one waits.
#include "sage_core/planners/robot_stall.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sage_core/planners/orca_planner.h"
#include "sage_core/planners/social_force_planner.h"

namespace sage {
namespace {

// A robot that moved `travelled` metres along +x over its whole 2.8 s history, now at the origin.
RobotObservation Moved(double travelled, const Eigen::Vector2d& goal) {
  RobotObservation r;
  r.goal = goal;
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = Eigen::Vector2d(-travelled * (kObsSteps - 1 - i) / (kObsSteps - 1), 0.0);
    r.valid[i] = true;
  }
  r.position = r.history.back();
  r.velocity = Eigen::Vector2d(travelled / ((kObsSteps - 1) * kStepDt), 0.0);
  return r;
}

TEST(RobotStall, SlowShortOfTheGoalWithAFullHistory) {
  const StallTest test;  // 1.5 m over 2.8 s
  const Eigen::Vector2d far(6.0, 0.0);
  EXPECT_TRUE(RobotStalled(Moved(0.0, far), test, 0.5));
  EXPECT_TRUE(RobotStalled(Moved(1.4, far), test, 0.5));
  EXPECT_FALSE(RobotStalled(Moved(1.6, far), test, 0.5));
  // At its goal (within d_goal) a standing robot is done, not stalled.
  EXPECT_FALSE(RobotStalled(Moved(0.0, {0.4, 0.0}), test, 0.5));
  EXPECT_TRUE(RobotStalled(Moved(0.0, {0.6, 0.0}), test, 0.5));
  // A robot that has just started (the harness pads its history as invalid) is not stalled.
  RobotObservation fresh = Moved(0.0, far);
  fresh.valid[0] = false;
  EXPECT_FALSE(RobotStalled(fresh, test, 0.5));
  // A shorter window ignores the early steps.
  StallTest short_window;
  short_window.steps = 3;
  EXPECT_TRUE(RobotStalled(fresh, short_window, 0.5));
  StallTest off;
  off.distance = 0.0;
  EXPECT_FALSE(RobotStalled(Moved(0.0, far), off, 0.5));
}

TEST(RobotStall, RejectsBadValuesWithTheOptionNamed) {
  const auto error = [](StallTest test) -> std::string {
    try {
      test.Validate("orca: ");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({}), "");
  StallTest t;
  t.distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error(t), "orca: stall_distance: must be in [0, 10] m");
  t = {};
  t.steps = kObsSteps;
  EXPECT_EQ(error(t), "orca: stall_steps: must be in [1, 7]");
  OrcaPlannerOptions orca;
  orca.stall_entity_responsibility = 0.0;
  EXPECT_THROW(OrcaPlanner{orca}, std::invalid_argument);
  orca = {};
  orca.stall_radius = -1.0;
  EXPECT_THROW(OrcaPlanner{orca}, std::invalid_argument);
  SocialForcePlannerOptions sf;
  sf.stall_entity_range_scale = 0.0;
  EXPECT_THROW(SocialForcePlanner{sf}, std::invalid_argument);
}

// A pedestrian standing 1.0 m ahead on the robot's way to a goal 6 m ahead, in a 1.4 m wide
// corridor, so that there is no way round.
Observation StandingPedestrianAhead(double travelled) {
  Observation obs;
  for (double side : {-1.0, 1.0}) {
    Obstacle wall;
    wall.center = {2.0, side * 0.8};
    wall.half_extents = {6.0, 0.1};
    obs.obstacles.push_back(wall);
  }
  obs.robots = {Moved(travelled, {6.0, 0.0})};
  EntityObservation e;
  e.role = Role::kPha;
  e.geometry = {0.5, 0.5};
  for (int i = 0; i < kObsSteps; ++i) {
    e.history[i] = Eigen::Vector2d(1.0, 0.0);
    e.valid[i] = true;
  }
  obs.entities = {e};
  return obs;
}

// Distance covered along +x by the plan's first step (0.4 s).
double FirstStep(Planner& planner, const Observation& obs) {
  return planner.Plan(obs, 0).chosen[0][0].x() * kStepDt;
}

TEST(OrcaPlanner, AStalledRobotEdgesTowardsAStandingPedestrianWhereAMovingOneWaits) {
  const Observation stalled = StandingPedestrianAhead(0.0);
  OrcaPlannerOptions off;
  off.stall.distance = 0.0;
  OrcaPlanner waits(off), breaks(OrcaPlannerOptions{});
  const double patient = FirstStep(waits, stalled);
  const double assertive = FirstStep(breaks, stalled);
  EXPECT_GT(assertive, patient + 0.02) << patient;
  // It still keeps off the pedestrian: its 0.3 m half-length plus the walker's circle.
  const double walker = CircumscribedRadius(0.5, 0.5);
  EXPECT_LT(assertive, 1.0 - 0.3 - walker + 1e-9);
  // A robot that has been moving (not stalled) plans as with the breaker off.
  const Observation moving = StandingPedestrianAhead(2.5);
  EXPECT_NEAR(FirstStep(breaks, moving), FirstStep(waits, moving), 1e-12);
}

TEST(SocialForcePlanner, AStalledRobotEdgesTowardsAStandingPedestrianWhereAMovingOneWaits) {
  const Observation stalled = StandingPedestrianAhead(0.0);
  SocialForcePlannerOptions off;
  off.stall.distance = 0.0;
  SocialForcePlanner waits(off), breaks(SocialForcePlannerOptions{});
  const double patient = FirstStep(waits, stalled), assertive = FirstStep(breaks, stalled);
  EXPECT_GT(assertive, patient + 0.02) << patient;
  // Both end where the walker's repulsion at contact balances the drive: the breaker shortens
  // the repulsion's range, not its strength at contact.
  const auto end_x = [&](SocialForcePlanner& p) {
    return IntegratePositions(stalled.robots[0].position, p.Plan(stalled, 0).chosen[0]).back().x();
  };
  EXPECT_LT(end_x(breaks), 1.0 - CircumscribedRadius(0.5, 0.5) - 0.25);
  const Observation moving = StandingPedestrianAhead(2.5);
  EXPECT_NEAR(FirstStep(breaks, moving), FirstStep(waits, moving), 1e-12);
}

// A car parked along +x with its flank at y = 0.9 and a goal 3.9 m beyond the flank: repelled by
// the car's box the robot settles on the goal; by the car's 2.4 m circumscribed circle (1.5 m
// nearer) it is held beyond d_goal (the vehicles' A = 12 m/s^2, B = 1 m reach that far).
TEST(SocialForcePlanner, ReachesAGoalBesideAParkedCar) {
  Observation obs;
  RobotObservation robot = Moved(0.0, {0.0, 4.8});
  for (Eigen::Vector2d& p : robot.history) p = Eigen::Vector2d(-2.5, 4.8);
  robot.position = robot.history.back();
  robot.velocity.setZero();
  robot.valid.fill(false);  // just started: not stalled
  robot.valid.back() = true;
  obs.robots = {robot};
  EntityObservation car;
  car.role = Role::kSsaa;
  car.geometry = {TraitsOf(Role::kSsaa).length, TraitsOf(Role::kSsaa).width};
  // It drove in along +x and stopped: its last 0.3 m give its heading.
  for (int i = 0; i < kObsSteps; ++i) {
    car.history[i] = Eigen::Vector2d(std::min(0.0, -0.3 + 0.1 * i), 0.0);
    car.valid[i] = true;
  }
  obs.entities = {car};
  ASSERT_GT(CircumscribedRadius(car.geometry.x(), car.geometry.y()), 1.7 + 0.5);
  SocialForcePlanner sf;
  const PlanSet plans = sf.Plan(obs, 0);
  const auto p = IntegratePositions(obs.robots[0].position, plans.chosen[0]);
  EXPECT_LT((p.back() - obs.robots[0].goal).norm(), 0.4) << p.back().transpose();
  SocialForcePlannerOptions circles;
  circles.forces.use_footprints = false;
  const PlanSet held = SocialForcePlanner(circles).Plan(obs, 0);
  const auto q = IntegratePositions(obs.robots[0].position, held.chosen[0]);
  EXPECT_GT((q.back() - obs.robots[0].goal).norm(), 0.6) << q.back().transpose();
}

}  // namespace
}  // namespace sage
