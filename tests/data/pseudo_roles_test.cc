// ETH/UCY pseudo-roles: the speed thresholds, the per-recording quantiles, all-PHA.
#include "sage_core/data/pseudo_roles.h"

#include <gtest/gtest.h>

namespace sage {
namespace {

TEST(PseudoRoles, NamesRoundTrip) {
  for (PseudoRoleStrategy s : {PseudoRoleStrategy::kSpeedThreshold,
                               PseudoRoleStrategy::kSpeedQuantile, PseudoRoleStrategy::kAllPha}) {
    EXPECT_EQ(ParsePseudoRoleStrategy(PseudoRoleStrategyName(s)), s);
  }
  EXPECT_EQ(PseudoRoleStrategyName(PseudoRoleStrategy::kSpeedThreshold), "speed_threshold");
  EXPECT_FALSE(ParsePseudoRoleStrategy("speed").has_value());
}

TEST(PseudoRoles, SpeedThresholdBoundaries) {
  const SpeedThresholds t;  // PHA < 2.0 <= HNAA <= 4.0 < SSAA (m/s)
  EXPECT_EQ(RoleFromMeanSpeed(0.0, t), Role::kPha);
  EXPECT_EQ(RoleFromMeanSpeed(1.99, t), Role::kPha);
  EXPECT_EQ(RoleFromMeanSpeed(2.0, t), Role::kHnaa);
  EXPECT_EQ(RoleFromMeanSpeed(4.0, t), Role::kHnaa);
  EXPECT_EQ(RoleFromMeanSpeed(4.01, t), Role::kSsaa);
  EXPECT_EQ(RoleFromMeanSpeed(1.5, SpeedThresholds{1.0, 1.4}), Role::kSsaa);
}

TEST(PseudoRoles, MeanObservedSpeedUsesConsecutiveValidSteps) {
  History h;
  HistoryMask valid{};
  for (int i = 0; i < kObsSteps; ++i) h[i] = Eigen::Vector2d(0.0, 0.0);
  // Valid steps 4..7 with displacements 0.4, 0.8 and 1.2 m: speeds 1, 2, 3 m/s -> mean 2.
  h[4] = {0.0, 0.0};
  h[5] = {0.4, 0.0};
  h[6] = {0.4, 0.8};
  h[7] = {1.6, 0.8};
  for (int i = 4; i < kObsSteps; ++i) valid[i] = true;
  EXPECT_NEAR(MeanObservedSpeed(h, valid), 2.0, 1e-12);
  // Step 5 masked: only the pair (6, 7) is left.
  valid[5] = false;
  EXPECT_NEAR(MeanObservedSpeed(h, valid), 3.0, 1e-12);
  // A single valid step: no speed, which reads as standing.
  HistoryMask one{};
  one[7] = true;
  EXPECT_EQ(MeanObservedSpeed(h, one), 0.0);
}

TEST(PseudoRoles, PercentileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0.9), 3.7);  // position 2.7
  EXPECT_DOUBLE_EQ(Percentile({5}, 0.98), 5.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2}, 1.0), 2.0);
  EXPECT_THROW(Percentile({}, 0.5), std::invalid_argument);
}

TEST(PseudoRoles, QuantilesOfOneHundredAndOneSpeeds) {
  // Speeds 0..100 in a shuffled order: p90 = 90, p98 = 98 exactly. Strictly above p90 and up to
  // p98 (91..98) -> HNAA, above p98 (99, 100) -> SSAA; 90 itself stays PHA.
  std::vector<std::optional<double>> speeds;
  for (int i = 0; i <= 100; ++i) speeds.push_back((i * 37) % 101);
  speeds.push_back(std::nullopt);  // a one-sample track: PHA, not counted
  const std::vector<Role> roles = RolesFromSpeedQuantiles(speeds, SpeedQuantiles{});
  ASSERT_EQ(roles.size(), speeds.size());
  int count[kNumRoles] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < roles.size(); ++i) {
    ++count[RoleId(roles[i])];
    if (!speeds[i]) {
      EXPECT_EQ(roles[i], Role::kPha);
      continue;
    }
    const double v = *speeds[i];
    const Role expected = v > 98 ? Role::kSsaa : v > 90 ? Role::kHnaa : Role::kPha;
    EXPECT_EQ(roles[i], expected) << "speed " << v;
  }
  EXPECT_EQ(count[RoleId(Role::kPha)], 92);  // 0..90 and the unknown one
  EXPECT_EQ(count[RoleId(Role::kHnaa)], 8);  // 91..98
  EXPECT_EQ(count[RoleId(Role::kSsaa)], 2);  // 99, 100
}

TEST(PseudoRoles, AssignPerStrategyOnTracks) {
  Recording rec;
  // Track speeds 0.5, 1.0, 1.5, 6.0 m/s (steps of 0.2, 0.4, 0.6, 2.4 m); a one-sample track.
  const double steps[] = {0.2, 0.4, 0.6, 2.4};
  for (int i = 0; i < 4; ++i) {
    std::vector<int> k;
    std::vector<Eigen::Vector2d> p;
    for (int s = 0; s < 5; ++s) {
      k.push_back(s);
      p.emplace_back(steps[i] * s, 0.0);
    }
    rec.tracks.push_back(MakeAgentTrack(i + 1, k, p));
  }
  rec.tracks.push_back(MakeAgentTrack(5, {3}, {Eigen::Vector2d(1, 1)}));
  EXPECT_NEAR(*MeanTrackSpeed(rec.tracks[3]), 6.0, 1e-12);
  EXPECT_FALSE(MeanTrackSpeed(rec.tracks[4]).has_value());

  AssignPseudoRoles(rec, PseudoRoleStrategy::kSpeedQuantile);
  // Known speeds {0.5, 1, 1.5, 6}: p90 = 1.5 + 0.7 * 4.5 = 4.65, p98 = 1.5 + 0.94 * 4.5 = 5.73.
  EXPECT_EQ(rec.tracks[0].role, Role::kPha);
  EXPECT_EQ(rec.tracks[1].role, Role::kPha);
  EXPECT_EQ(rec.tracks[2].role, Role::kPha);
  EXPECT_EQ(rec.tracks[3].role, Role::kSsaa);
  EXPECT_EQ(rec.tracks[4].role, Role::kPha);

  AssignPseudoRoles(rec, PseudoRoleStrategy::kAllPha);
  for (const AgentTrack& t : rec.tracks) EXPECT_EQ(t.role, Role::kPha);
  AssignPseudoRoles(rec, PseudoRoleStrategy::kSpeedThreshold);
  for (const AgentTrack& t : rec.tracks) EXPECT_FALSE(t.role.has_value());
}

}  // namespace
}  // namespace sage
