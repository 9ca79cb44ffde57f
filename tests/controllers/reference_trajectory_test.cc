// Reference pose trajectories built from planned velocities: knots, headings,
// rates, the hold rules, continuity.
#include "controllers/reference_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "controllers/velocity_kinematics.h"

namespace sage {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.4;

ReferenceOptions Timing(HeadingTiming timing) {
  ReferenceOptions options;
  options.heading_timing = timing;
  return options;
}

TEST(ReferenceTrajectoryTest, PositionsIntegrateThePlanPiecewiseLinearly) {
  const double t0 = 12.4;
  const ReferenceTrajectory ref({1.0, 2.0}, 0.0, {{1.0, 0.0}, {0.5, 0.5}, {0.0, -2.0}}, kDt, t0);
  ASSERT_EQ(ref.knots().size(), 4u);
  // p^t = p^0 + dt sum v^tau.
  EXPECT_TRUE(ref.knots()[1].isApprox(Eigen::Vector2d(1.4, 2.0)));
  EXPECT_TRUE(ref.knots()[2].isApprox(Eigen::Vector2d(1.6, 2.2)));
  EXPECT_TRUE(ref.knots()[3].isApprox(Eigen::Vector2d(1.6, 1.4)));
  EXPECT_DOUBLE_EQ(ref.end_time(), t0 + 3 * kDt);
  for (int t = 0; t < 3; ++t) {
    EXPECT_LT((ref.Sample(t0 + t * kDt).pose.position - ref.knots()[t]).norm(), 1e-12);
  }
  // A quarter of the way into segment 2 (v^2 = (0.5, 0.5)).
  EXPECT_LT((ref.Sample(t0 + 1.25 * kDt).pose.position - Eigen::Vector2d(1.45, 2.05)).norm(),
            1e-12);
}

TEST(ReferenceTrajectoryTest, MidpointTimingReachesEachHeadingMidSegment) {
  // theta^0 = 0, theta^1 = 0, theta^2 = pi/2: a 90 degree turn within one step.
  const ReferenceTrajectory ref({0, 0}, 0.0, {{1, 0}, {0, 1}}, kDt, 0.0,
                                Timing(HeadingTiming::kSegmentMidpoint));
  const ReferenceSample mid1 = ref.Sample(0.5 * kDt);
  EXPECT_NEAR(mid1.pose.yaw, 0.0, 1e-9);
  EXPECT_NEAR(mid1.v_ref, 1.0, 1e-9);
  // At knot 1, half way through the turn, at omega^2 = (pi/2) / 0.4 = 3.93
  // rad/s.
  const ReferenceSample knot1 = ref.Sample(kDt);
  EXPECT_NEAR(knot1.pose.yaw, kPi / 4, 1e-6);
  EXPECT_NEAR(knot1.omega_ref, (kPi / 2) / kDt, 1e-5);
  // v_ref is v^2 = (0, 1) along the heading pi/4.
  EXPECT_NEAR(knot1.v_ref, std::cos(kPi / 4), 1e-6);
  const ReferenceSample mid2 = ref.Sample(1.5 * kDt);
  EXPECT_NEAR(mid2.pose.yaw, kPi / 2, 1e-6);
  EXPECT_NEAR(mid2.omega_ref, 0.0, 1e-12);  // held over the last half-segment
  EXPECT_NEAR(mid2.v_ref, 1.0, 1e-6);
}

TEST(ReferenceTrajectoryTest, SegmentEndTimingReachesEachHeadingAtItsKnot) {
  const ReferenceTrajectory ref({0, 0}, 0.0, {{1, 0}, {0, 1}}, kDt, 0.0,
                                Timing(HeadingTiming::kSegmentEnd));
  EXPECT_NEAR(ref.Sample(kDt).pose.yaw, 0.0, 1e-9);
  const ReferenceSample mid2 = ref.Sample(1.5 * kDt);
  EXPECT_NEAR(mid2.pose.yaw, kPi / 4, 1e-6);
  EXPECT_NEAR(mid2.omega_ref, (kPi / 2) / kDt, 1e-5);  // omega^2 over segment 2
  // Knot timing turns from theta^0 to theta^1 over the first segment.
  const ReferenceTrajectory turn({0, 0}, 0.3, {{1, 0}}, kDt, 0.0,
                                 Timing(HeadingTiming::kSegmentEnd));
  EXPECT_NEAR(turn.Sample(0.0).pose.yaw, 0.3, 1e-12);
  EXPECT_NEAR(turn.Sample(0.5 * kDt).pose.yaw, 0.15, 1e-6);
  EXPECT_NEAR(turn.Sample(0.5 * kDt).omega_ref, -0.3 / kDt, 1e-5);
}

TEST(ReferenceTrajectoryTest, HeadingTurnsTheShortWayAcrossPi) {
  // Directions pi - atan(0.1), then -pi + atan(0.1): a left turn of 0.2 rad,
  // not a spin.
  const ReferenceTrajectory ref({0, 0}, kPi, {{-1.0, 0.1}, {-1.0, -0.1}}, kDt, 0.0);
  const ReferenceSample s = ref.Sample(kDt);  // between the two midpoints
  EXPECT_NEAR(s.omega_ref, 2 * std::atan(0.1) / kDt, 1e-5);
  EXPECT_NEAR(std::abs(s.pose.yaw), kPi, 1e-6);
  EXPECT_NEAR(ref.Sample(1.5 * kDt).pose.yaw, -kPi + std::atan(0.1), 1e-6);
}

TEST(ReferenceTrajectoryTest, NearZeroVelocityHoldsThePreviousHeading) {
  // v^1 is 2 cm/s of noise (below heading_min_speed = 0.05): theta^1 = theta^0
  // = 0.7. v^3 = 0 holds theta^2 = pi/2.
  const ReferenceTrajectory ref({0, 0}, 0.7, {{0.01, -0.02}, {0.0, 1.0}, {0.0, 0.0}}, kDt, 0.0);
  ASSERT_EQ(ref.headings().size(), 4u);
  EXPECT_DOUBLE_EQ(ref.headings()[1], 0.7);
  EXPECT_NEAR(ref.headings()[2], kPi / 2, 1e-6);
  EXPECT_DOUBLE_EQ(ref.headings()[3], ref.headings()[2]);
  const ReferenceSample s = ref.Sample(0.25 * kDt);
  EXPECT_DOUBLE_EQ(s.pose.yaw, 0.7);
  EXPECT_DOUBLE_EQ(s.omega_ref, 0.0);
  // The slow segment still moves the reference; v_ref is its component along
  // the heading.
  EXPECT_NEAR(s.v_ref, 0.01 * std::cos(0.7) - 0.02 * std::sin(0.7), 1e-12);
  const ReferenceSample still = ref.Sample(2.6 * kDt);
  EXPECT_NEAR(still.pose.yaw, kPi / 2, 1e-6);
  EXPECT_DOUBLE_EQ(still.v_ref, 0.0);
  EXPECT_DOUBLE_EQ(still.omega_ref, 0.0);
  // The SPEC's metric has no such rule: atan2(-0.02, 0.01 + eps) is -63
  // degrees.
  EXPECT_NEAR(ComputeVelocityKinematics({{0.01, -0.02}}, 0.7, kDt).heading[0],
              std::atan2(-0.02, 0.01), 1e-4);
}

TEST(ReferenceTrajectoryTest, HoldsStartBeforeAndFinalPoseAfterThePlan) {
  const double t0 = 5.0;
  const ReferenceTrajectory ref({2, -1}, 0.25, {{1, 1}, {0, 2}}, kDt, t0);
  const ReferenceSample before = ref.Sample(t0 - 1.0);
  EXPECT_TRUE(before.pose.position.isApprox(Eigen::Vector2d(2, -1)));
  EXPECT_DOUBLE_EQ(before.pose.yaw, 0.25);
  EXPECT_EQ(before.v_ref, 0.0);
  EXPECT_EQ(before.omega_ref, 0.0);
  for (double t : {ref.end_time(), ref.end_time() + 0.01, ref.end_time() + 100.0}) {
    const ReferenceSample after = ref.Sample(t);
    EXPECT_LT((after.pose.position - Eigen::Vector2d(2.4, 0.2)).norm(), 1e-12);
    EXPECT_NEAR(after.pose.yaw, kPi / 2, 1e-6);
    EXPECT_EQ(after.v_ref, 0.0);
    EXPECT_EQ(after.omega_ref, 0.0);
  }
  // An empty plan holds the start pose at all times.
  const ReferenceTrajectory empty({3, 4}, -1.0, {}, kDt, t0);
  EXPECT_TRUE(empty.Sample(t0 + 1.0).pose.position.isApprox(Eigen::Vector2d(3, 4)));
  EXPECT_DOUBLE_EQ(empty.Sample(t0 + 1.0).pose.yaw, -1.0);
}

// Samples a plan that turns both ways, reverses and crosses +-pi every
// millisecond, checking that pose and heading never jump (the rate bounds the
// step) and that omega_ref is the rate at which the heading actually changes.
void ExpectContinuous(HeadingTiming timing) {
  const std::vector<Eigen::Vector2d> plan = {{1, 0},       {0.8, 0.6}, {-0.5, 1.0},
                                             {-1, 0.05},   {-1, -0.3}, {0.0, 0.0},
                                             {-0.2, -1.0}, {1.2, 0.1}, {-1.0, 0.0}};
  const double t0 = 1.0;
  const ReferenceTrajectory ref({0, 0}, 0.4, plan, kDt, t0, Timing(timing));
  double max_rate = 0.0;
  for (size_t i = 1; i < ref.headings().size(); ++i) {
    max_rate = std::max(max_rate, std::abs(ref.headings()[i] - ref.headings()[i - 1]));
  }
  max_rate /= 0.5 * kDt;  // the shortest heading span is the first half-segment
  const double step = 1e-3;
  ReferenceSample previous = ref.Sample(t0 - 0.1);
  for (double t = t0 - 0.1 + step; t < ref.end_time() + 0.1; t += step) {
    const ReferenceSample s = ref.Sample(t);
    const double turn = WrapAngle(s.pose.yaw - previous.pose.yaw);
    EXPECT_LE(std::abs(turn), max_rate * step + 1e-9) << "t = " << t;
    EXPECT_LE((s.pose.position - previous.pose.position).norm(), 1.3 * step + 1e-9);
    // Away from heading nodes the rate is constant over the step and integrates
    // exactly.
    if (std::abs(s.omega_ref - previous.omega_ref) < 1e-12) {
      EXPECT_NEAR(turn, s.omega_ref * step, 1e-9) << "t = " << t;
    }
    previous = s;
  }
}

TEST(ReferenceTrajectoryTest, HeadingAndPositionAreContinuous) {
  ExpectContinuous(HeadingTiming::kSegmentMidpoint);
  ExpectContinuous(HeadingTiming::kSegmentEnd);
}

TEST(ReferenceTrajectoryTest, ReversalSlowsTheFeedforwardToZero) {
  // Forward then straight back: the heading swings from 0 to pi around the knot
  // at rate pi / dt, and v_ref, the planned velocity along it, falls as cos to
  // zero at the knot (heading pi/2) and rises again; the robot stops and turns
  // instead of circling at full speed.
  const ReferenceTrajectory ref({0, 0}, 0.0, {{1, 0}, {-1, 0}}, kDt, 0.0);
  EXPECT_NEAR(ref.Sample(0.5 * kDt).v_ref, 1.0, 1e-9);
  for (double f : {0.6, 0.75, 0.9, 1.1, 1.25, 1.4}) {
    const double swing = kPi * (f - 0.5);  // heading at f dt
    EXPECT_NEAR(ref.Sample(f * kDt).v_ref, std::abs(std::cos(swing)), 1e-6) << "f = " << f;
  }
  EXPECT_NEAR(ref.Sample(kDt).v_ref, 0.0, 1e-6);
  EXPECT_NEAR(ref.Sample(1.5 * kDt).v_ref, 1.0, 1e-6);  // heading pi, along it
  // With knot timing the heading lags and v^2 points backwards against it.
  EXPECT_LT(ReferenceTrajectory({0, 0}, 0.0, {{1, 0}, {-1, 0}}, kDt, 0.0,
                                Timing(HeadingTiming::kSegmentEnd))
                .Sample(1.1 * kDt)
                .v_ref,
            0.0);
}

TEST(ReferenceTrajectoryTest, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ReferenceTrajectory({0, 0}, 0.0, {{1, 0}}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory({0, 0}, 0.0, {{1, nan}}, kDt, 0.0), std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory({nan, 0}, 0.0, {{1, 0}}, kDt, 0.0), std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory({0, 0}, nan, {{1, 0}}, kDt, 0.0), std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory({0, 0}, 0.0, {{1, 0}}, kDt, nan), std::invalid_argument);
  ReferenceOptions bad;
  bad.heading_min_speed = -1.0;
  EXPECT_THROW(ReferenceTrajectory({0, 0}, 0.0, {{1, 0}}, kDt, 0.0, bad), std::invalid_argument);
  const ReferenceTrajectory ok({0, 0}, 0.0, {{1, 0}}, kDt, 0.0);
  EXPECT_THROW(ok.Sample(nan), std::invalid_argument);
}

}  // namespace
}  // namespace sage
