#include "sage_core/model/perception.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sage {
namespace {

EntityObservation Standing(Role role, Eigen::Vector2d at, Eigen::Vector2d geometry) {
  EntityObservation e;
  e.role = role;
  e.geometry = geometry;
  e.history.fill(at);
  e.valid.fill(true);
  return e;
}

TEST(PerceptionTest, PairRadiusFollowsSizeAndSpeed) {
  const PerceptionConfig config;
  // A standing pedestrian: Hall's 3.6 m.
  EXPECT_DOUBLE_EQ(PairRadius(Standing(Role::kPha, {0, 0}, {0.5, 0.5}), config), 3.6);
  // Point data counts as a pedestrian-sized agent (no shrinking below 3.6 m).
  EXPECT_DOUBLE_EQ(PairRadius(Standing(Role::kPha, {0, 0}, {0, 0}), config), 3.6);
  // A parked car: 3.6 + (r_car - r_pha) with r = half the diagonal.
  const double r_car = 0.5 * std::hypot(4.5, 1.8), r_pha = 0.5 * std::hypot(0.5, 0.5);
  EXPECT_NEAR(PairRadius(Standing(Role::kSsaa, {0, 0}, {4.5, 1.8}), config), 3.6 + r_car - r_pha,
              1e-12);
  // A cyclist at 4 m/s over the last step: + 1 s * (4 - 1.3).
  EntityObservation bike = Standing(Role::kHnaa, {0, 0}, {1.8, 0.6});
  bike.history[kObsSteps - 2] = Eigen::Vector2d(-1.6, 0.0);  // 1.6 m in 0.4 s
  const double r_bike = 0.5 * std::hypot(1.8, 0.6);
  EXPECT_NEAR(PairRadius(bike, config), 3.6 + (r_bike - r_pha) + 2.7, 1e-12);
  // A fast car is capped by the sensing range.
  EntityObservation car = Standing(Role::kSsaa, {0, 0}, {4.5, 1.8});
  car.history[kObsSteps - 2] = Eigen::Vector2d(-4.0, 0.0);  // 10 m/s
  EXPECT_DOUBLE_EQ(PairRadius(car, config), 10.0);
}

TEST(PerceptionTest, PerceivedEntitiesAreWithinRadiusNearestFirstAndCapped) {
  Observation o;
  RobotObservation a, b;
  a.position = {0, 0};
  b.position = {10, 0};
  o.robots = {a, b};
  o.entities.push_back(Standing(Role::kPha, {3.0, 0}, {0.5, 0.5}));     // 3.0 from a
  o.entities.push_back(Standing(Role::kPha, {5.0, 0}, {0.5, 0.5}));     // 5.0 from both: out
  o.entities.push_back(Standing(Role::kPha, {9.0, 0.5}, {0.5, 0.5}));   // 1.1 from b
  o.entities.push_back(Standing(Role::kSsaa, {5.0, 4.0}, {4.5, 1.8}));  // 6.4 from both: out
  o.entities.push_back(
      Standing(Role::kSsaa, {14.5, 0}, {4.5, 1.8}));  // 4.5 from b: car radius 5.67
  EntityObservation unobserved = Standing(Role::kPha, {0.5, 0}, {0.5, 0.5});
  unobserved.valid[kObsSteps - 1] = false;  // not observed now
  o.entities.push_back(unobserved);
  PerceptionConfig config;
  EXPECT_EQ(PerceivedEntities(o, config), (std::vector<int>{2, 0, 4}));
  config.max_entities = 2;
  EXPECT_EQ(PerceivedEntities(o, config), (std::vector<int>{2, 0}));
}

}  // namespace
}  // namespace sage
