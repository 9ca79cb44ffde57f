// The Social Force planner's headway: a robot that has not stalled closes on a pedestrian ahead
// no faster than it could stop `margin` short of it, so it never follows one into contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sage_core/planners/social_force_planner.h"

namespace sage {
namespace {

// A 1.6 m corridor along +x (no way round), a pedestrian standing `ahead` metres in front of a
// robot that has driven at 1 m/s for its whole history towards a goal 12 m away.
Observation WalkerStandingAhead(double ahead) {
  Observation obs;
  for (double side : {-1.0, 1.0}) {
    Obstacle wall;
    wall.center = {6.0, side * 0.9};
    wall.half_extents = {10.0, 0.1};
    obs.obstacles.push_back(wall);
  }
  RobotObservation r;
  r.goal = {12.0, 0.0};
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = Eigen::Vector2d(-1.0 * (kObsSteps - 1 - i) * kStepDt, 0.0);
    r.valid[i] = true;
  }
  r.position = r.history.back();
  r.velocity = {1.0, 0.0};
  obs.robots = {r};
  EntityObservation e;
  e.role = Role::kPha;
  e.geometry = {0.5, 0.5};
  for (int i = 0; i < kObsSteps; ++i) {
    e.history[i] = Eigen::Vector2d(ahead, 0.0);
    e.valid[i] = true;
  }
  obs.entities = {e};
  return obs;
}

// The smallest gap between the robot's and the walker's circles over the plan's steps.
double MinGap(const Observation& obs, const PlanSet& plans) {
  const double radii = CircumscribedRadius(obs.robots[0].geometry.x(), obs.robots[0].geometry.y()) +
                       CircumscribedRadius(0.5, 0.5);
  const Eigen::Vector2d walker = obs.entities[0].position();
  double gap = 1e9;
  for (const Eigen::Vector2d& p : IntegratePositions(obs.robots[0].position, plans.chosen[0])) {
    gap = std::min(gap, (p - walker).norm() - radii);
  }
  return gap;
}

TEST(SocialForceHeadway, StopsShortOfAPedestrianStandingInTheWay) {
  const Observation obs = WalkerStandingAhead(2.0);
  const SocialForcePlannerOptions with;
  SocialForcePlannerOptions without;
  without.headway.deceleration = 0.0;
  const double kept = MinGap(obs, SocialForcePlanner(with).Plan(obs, 0));
  const double forces_only = MinGap(obs, SocialForcePlanner(without).Plan(obs, 0));
  EXPECT_GE(kept, with.headway.margin - 1e-9);
  EXPECT_LT(forces_only, with.headway.margin) << "the forces alone keep " << forces_only;
}

TEST(SocialForceHeadway, FirstStepIsNoFasterThanItCouldStopIn) {
  // v t_r + v^2 / (2 a) = gap - margin at the start bounds the speed of the first substep; the
  // plan's first 0.4 s step, averaged over shrinking gaps, is at most that.
  const Observation obs = WalkerStandingAhead(1.6);
  const SocialForcePlannerOptions options;
  const auto& h = options.headway;
  const double radii = CircumscribedRadius(obs.robots[0].geometry.x(), obs.robots[0].geometry.y()) +
                       CircumscribedRadius(0.5, 0.5);
  const double room = 1.6 - radii - h.margin;
  ASSERT_GT(room, 0.0);
  const double allowed =
      h.deceleration * (std::sqrt(h.reaction_time * h.reaction_time + 2.0 * room / h.deceleration) -
                        h.reaction_time);
  ASSERT_LT(allowed, 1.0);  // the robot must brake from its 1 m/s
  const PlanSet plans = SocialForcePlanner(options).Plan(obs, 0);
  EXPECT_LE(plans.chosen[0][0].x(), allowed + 1e-9);
  EXPECT_GT(plans.chosen[0][0].x(), 0.0);  // it slows down, it does not freeze
}

TEST(SocialForceHeadway, AnOncomingPedestrianIsLeftToTheForces) {
  // Braking for a walker coming the other way would only shorten the time both have to turn.
  Observation obs = WalkerStandingAhead(3.0);
  for (int i = 0; i < kObsSteps; ++i) {
    obs.entities[0].history[i] = Eigen::Vector2d(3.0 + 1.0 * (kObsSteps - 1 - i) * kStepDt, 0.0);
  }
  SocialForcePlannerOptions without;
  without.headway.deceleration = 0.0;
  const PlanSet a = SocialForcePlanner(SocialForcePlannerOptions{}).Plan(obs, 0);
  const PlanSet b = SocialForcePlanner(without).Plan(obs, 0);
  // The same plan while they approach (2 s; they meet after about 1.5 s); once the walker is
  // beside the robot it no longer walks towards it, and the headway applies again.
  for (int t = 0; t < 5; ++t) {
    EXPECT_NEAR((a.chosen[0][t] - b.chosen[0][t]).norm(), 0.0, 1e-12) << t;
  }
}

TEST(SocialForceHeadway, RejectsBadValuesWithTheFieldNamed) {
  const auto expect_rejected = [](const SocialForcePlannerOptions& options, const char* field) {
    try {
      SocialForcePlanner planner(options);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SocialForcePlannerOptions o;
  o.headway.deceleration = -1.0;
  expect_rejected(o, "headway_deceleration");
  o = {};
  o.headway.reaction_time = std::nan("");
  expect_rejected(o, "headway_reaction_time");
  o = {};
  o.headway.margin = 3.0;
  expect_rejected(o, "headway_margin");
  o = {};
  o.headway.range = INFINITY;
  expect_rejected(o, "headway_range");
  o = {};
  o.headway.oncoming_speed = -0.1;
  expect_rejected(o, "headway_oncoming_speed");
  o = {};
  o.yield_range = -1.0;
  expect_rejected(o, "yield_range");
  o = {};
  o.yield_distance = std::nan("");
  expect_rejected(o, "yield_distance");
  o = {};
  o.yield_speed = 50.0;
  expect_rejected(o, "yield_speed");
}

}  // namespace
}  // namespace sage
