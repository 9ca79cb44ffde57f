#include <gtest/gtest.h>

#include <cmath>

#include "sage_core/planners/constant_velocity.h"
#include "sage_core/planners/social_force_planner.h"

namespace sage {
namespace {

RobotObservation Robot(Eigen::Vector2d position, Eigen::Vector2d velocity, Eigen::Vector2d goal) {
  RobotObservation r;
  r.position = position;
  r.velocity = velocity;
  r.goal = goal;
  r.heading = std::atan2(velocity.y(), velocity.x() + 1e-6);
  for (int i = 0; i < kObsSteps; ++i) {
    r.history[i] = position - (kObsSteps - 1 - i) * kStepDt * velocity;
    r.valid[i] = true;
  }
  return r;
}

EntityObservation Walker(Eigen::Vector2d position, Eigen::Vector2d velocity) {
  EntityObservation e;
  e.role = Role::kPha;
  e.geometry = {0.5, 0.5};
  for (int i = 0; i < kObsSteps; ++i) {
    e.history[i] = position - (kObsSteps - 1 - i) * kStepDt * velocity;
    e.valid[i] = true;
  }
  return e;
}

TEST(ConstantVelocityPlanner, ExtrapolatesTheCurrentVelocity) {
  Observation obs;
  obs.robots = {Robot({0, 0}, {0.5, 0.2}, {10, 0}), Robot({1, 1}, {0, 0}, {5, 5})};
  ConstantVelocityPlanner planner;
  EXPECT_EQ(planner.Name(), "constant_velocity");
  const PlanSet plans = planner.Plan(obs, 0);
  ASSERT_EQ(plans.robot_samples.size(), 1u);
  ASSERT_EQ(plans.chosen.size(), 2u);
  for (int t = 0; t < kPredSteps; ++t) {
    EXPECT_EQ(plans.chosen[0][t], Eigen::Vector2d(0.5, 0.2));
    EXPECT_EQ(plans.chosen[1][t], Eigen::Vector2d(0, 0));
  }
  EXPECT_EQ(plans.choice, "single deterministic plan");
  EXPECT_EQ(plans.chosen_sample, 0);
}

TEST(ConstantVelocityPlanner, HeadsForTheGoalAndStopsOnIt) {
  ConstantVelocityOptions options;
  options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
  ConstantVelocityPlanner planner(options);
  Observation obs;
  // Slow robot: cruise speed 1 m/s; the goal 2.2 m away is reached in 5 full steps and a 0.2 m one.
  obs.robots = {Robot({0, 0}, {0.0, 0.3}, {0, 2.2}),
                // Fast robot keeps its speed, capped at v_max = 3 m/s; goal at (30, 40).
                Robot({0, 0}, {4.0, 0.0}, {30, 40}), Robot({0, 0}, {2.0, 0.0}, {-30, 40})};
  const PlanSet plans = planner.Plan(obs, 0);
  for (int t = 0; t < 5; ++t)
    EXPECT_NEAR((plans.chosen[0][t] - Eigen::Vector2d(0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((plans.chosen[0][5] - Eigen::Vector2d(0, 0.5)).norm(), 0.0, 1e-12);
  for (int t = 6; t < kPredSteps; ++t) EXPECT_EQ(plans.chosen[0][t], Eigen::Vector2d(0, 0));
  const auto end = IntegratePositions(obs.robots[0].position, plans.chosen[0]);
  EXPECT_NEAR((end.back() - Eigen::Vector2d(0, 2.2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((plans.chosen[1][0] - Eigen::Vector2d(1.8, 2.4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((plans.chosen[2][11] - Eigen::Vector2d(-1.2, 1.6)).norm(), 0.0, 1e-12);
}

double MinDistance(const Observation& obs, const VelocitySequence& plan, const Eigen::Vector2d& p_e,
                   const Eigen::Vector2d& v_e) {
  const auto p = IntegratePositions(obs.robots[0].position, plan);
  double best = 1e9;
  for (int t = 0; t < kPredSteps; ++t) {
    best = std::min(best, (p[t] - (p_e + (t + 1) * kStepDt * v_e)).norm());
  }
  return best;
}

TEST(SocialForcePlanner, AvoidsAHeadOnPedestrianWhereConstantVelocityCollides) {
  Observation obs;
  obs.robots = {Robot({0, 0}, {1.0, 0.0}, {12, 0})};
  const Eigen::Vector2d p_e(6.0, 0.15), v_e(-1.3, 0.0);
  obs.entities = {Walker(p_e, v_e)};
  // Margin m = d_safe + r_robot + r_walker with circumscribed radii (SPEC section 2).
  const double margin =
      SafetyMargin(obs.profile, CircumscribedRadius(0.6, 0.5), CircumscribedRadius(0.5, 0.5));
  ConstantVelocityPlanner cv;
  const double cv_distance = MinDistance(obs, cv.Plan(obs, 0).chosen[0], p_e, v_e);
  EXPECT_LT(cv_distance, margin);
  SocialForcePlanner sf;
  const PlanSet plans = sf.Plan(obs, 0);
  ASSERT_EQ(plans.robot_samples.size(), 1u);
  const double sf_distance = MinDistance(obs, plans.chosen[0], p_e, v_e);
  EXPECT_GT(sf_distance, margin) << "constant velocity: " << cv_distance;
  for (const auto& v : plans.chosen[0]) EXPECT_LE(v.norm(), obs.profile.v_max + 1e-12);
  // Still makes progress towards the goal.
  EXPECT_GT(IntegratePositions(obs.robots[0].position, plans.chosen[0]).back().x(), 3.0);
}

TEST(SocialForcePlanner, KeepsOffWallsAndCapsSpeed) {
  Observation obs;
  obs.profile.v_max = 0.8;
  obs.robots = {Robot({0, 0}, {0.5, 0.0}, {10, 0})};
  Obstacle wall;  // a wall whose face runs 0.7 m left of the straight path
  wall.center = {5, 1.2};
  wall.half_extents = {5, 0.5};
  obs.obstacles = {wall};
  SocialForcePlanner sf;
  const PlanSet plans = sf.Plan(obs, 0);
  const auto p = IntegratePositions(obs.robots[0].position, plans.chosen[0]);
  for (int t = 0; t < kPredSteps; ++t) {
    EXPECT_LE(plans.chosen[0][t].norm(), 0.8 + 1e-12);
    EXPECT_LT(p[t].y(), 0.0 + 1e-12);  // pushed away from the wall, never towards it
  }
  EXPECT_LT(p.back().y(), -0.01);
}

}  // namespace
}  // namespace sage
