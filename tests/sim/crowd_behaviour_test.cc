#include "sage_core/sim/crowd_behaviour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace sage {
namespace {

Scenario Crowd(int simulated, int replayed) {
  Scenario s;
  for (int i = 0; i < simulated; ++i) {
    EntitySpec e;
    e.name = "walker" + std::to_string(i);
    SocialForceBehaviour b;
    b.waypoints = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(-1.0, 0.0)};
    b.loop = true;
    e.behaviour = b;
    s.entities.push_back(e);
  }
  for (int i = 0; i < replayed; ++i) {
    EntitySpec e;
    e.name = "replay" + std::to_string(i);
    e.trajectory = TimedTrajectory{0.0, 0.4, {Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()}};
    s.entities.push_back(e);
  }
  return s;
}

std::string Cases(const Scenario& s) {
  std::string out;
  for (const EntitySpec& e : s.entities) {
    if (!e.behaviour) continue;
    const SocialForceBehaviour& b = *e.behaviour;
    if (b.robot_awareness == RobotAwareness::kInvisible) {
      out += 'i';
    } else if (b.attention == Attention::kDistracted) {
      out += 'd';
    } else if (b.attention == Attention::kHurried) {
      out += 'h';
    } else {
      out += '.';
    }
  }
  return out;
}

TEST(CrowdBehaviourMix, AssignsRoundedDisjointSharesOfTheSimulatedEntitiesOnly) {
  Scenario s = Crowd(12, 3);
  CrowdBehaviourMix mix;
  mix.routes = EntityRouteMode::kOnce;
  mix.invisible_share = 0.25;   // 3 of 12
  mix.distracted_share = 0.2;   // 2.4 -> 2
  mix.hurried_share = 1.0 / 6;  // 2
  ApplyCrowdBehaviourMix(mix, 7, s);
  const std::string cases = Cases(s);
  ASSERT_EQ(cases.size(), 12u);
  EXPECT_EQ(std::count(cases.begin(), cases.end(), 'i'), 3);
  EXPECT_EQ(std::count(cases.begin(), cases.end(), 'd'), 2);
  EXPECT_EQ(std::count(cases.begin(), cases.end(), 'h'), 2);
  for (const EntitySpec& e : s.entities) {
    if (e.behaviour) {
      EXPECT_FALSE(e.behaviour->loop) << e.name;
      // Invisible entities keep their attention: the two axes are disjoint cases here.
      if (e.behaviour->robot_awareness == RobotAwareness::kInvisible) {
        EXPECT_EQ(e.behaviour->attention, Attention::kAttentive);
      }
    } else {
      EXPECT_TRUE(e.trajectory.has_value());  // replayed entities stay replayed
    }
  }
}

TEST(CrowdBehaviourMix, WalkedOnceARoundTripEndsAtItsFarthestWaypoint) {
  // The generator's route through the bottleneck's gap: into the other room and back.
  Scenario s = Crowd(1, 0);
  SocialForceBehaviour& b = *s.entities[0].behaviour;
  b.start = {6.0, 4.0};
  b.waypoints = {{1.2, 0.0}, {-1.2, 0.0}, {-8.0, 5.0}, {-1.2, 0.0}, {1.2, 0.0}, {6.0, 1.0}};
  CrowdBehaviourMix mix;
  mix.routes = EntityRouteMode::kOnce;
  ApplyCrowdBehaviourMix(mix, 1, s);
  ASSERT_EQ(b.waypoints.size(), 3u);
  EXPECT_EQ(b.waypoints.back(), Eigen::Vector2d(-8.0, 5.0));
  EXPECT_FALSE(b.loop);
}

TEST(CrowdBehaviourMix, TheSameSeedDrawsTheSameEntitiesAndOtherSeedsOthers) {
  CrowdBehaviourMix mix;
  mix.invisible_share = 0.5;
  std::vector<std::string> draws;
  for (uint64_t seed : {1, 1, 2, 3, 4}) {
    Scenario s = Crowd(10, 0);
    ApplyCrowdBehaviourMix(mix, seed, s);
    draws.push_back(Cases(s));
  }
  EXPECT_EQ(draws[0], draws[1]);
  // Four seeds all drawing the same 5 of 10 would be a broken permutation (chance 1/252^3).
  EXPECT_FALSE(draws[0] == draws[2] && draws[0] == draws[3] && draws[0] == draws[4]);
}

TEST(CrowdBehaviourMix, TheDefaultLeavesLoopingAttentiveAwareEntities) {
  Scenario s = Crowd(4, 0);
  const CrowdBehaviourMix mix;
  EXPECT_TRUE(mix.IsDefault());
  ApplyCrowdBehaviourMix(mix, 3, s);
  EXPECT_EQ(Cases(s), "....");
  for (const EntitySpec& e : s.entities) EXPECT_TRUE(e.behaviour->loop);
}

TEST(CrowdBehaviourMix, RejectsNanNegativeAndOversizedShares) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [invisible, distracted, hurried] :
       std::vector<std::tuple<double, double, double>>{
           {nan, 0.0, 0.0}, {-0.1, 0.0, 0.0}, {0.0, 1.5, 0.0}, {0.5, 0.3, 0.3}}) {
    CrowdBehaviourMix mix;
    mix.invisible_share = invisible;
    mix.distracted_share = distracted;
    mix.hurried_share = hurried;
    EXPECT_THROW(mix.Validate(), std::invalid_argument);
  }
  EXPECT_EQ(ParseEntityRouteMode("once"), EntityRouteMode::kOnce);
  EXPECT_EQ(ParseEntityRouteMode("loop"), EntityRouteMode::kLoop);
  EXPECT_FALSE(ParseEntityRouteMode("twice").has_value());
}

}  // namespace
}  // namespace sage
