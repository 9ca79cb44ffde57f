// Kinematic quantities of planned velocity sequences against hand-computed
// values.
#include "controllers/velocity_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sage {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.4;

TEST(VelocityKinematicsTest, HeadingSpeedLateralAndYawRateByHand) {
  // v^1 = (3, 4): a 3-4-5 triangle, so sin(theta^1) = 0.8 and cos(theta^1) =
  // 0.6.
  const auto k = ComputeVelocityKinematics({{3.0, 4.0}, {0.0, 2.0}}, /*theta0=*/0.0, kDt);
  ASSERT_EQ(k.heading.size(), 2u);
  EXPECT_NEAR(k.heading[0], std::atan2(4.0, 3.0), 1e-6);
  EXPECT_NEAR(k.heading[1], kPi / 2, 1e-6);
  EXPECT_DOUBLE_EQ(k.speed[0], 5.0);
  EXPECT_DOUBLE_EQ(k.speed[1], 2.0);
  // Lateral velocity against the previous heading: theta^0 = 0, then theta^1.
  EXPECT_NEAR(k.lateral[0], 4.0, 1e-12);       // -3 sin 0 + 4 cos 0
  EXPECT_NEAR(k.lateral[1], 2.0 * 0.6, 1e-6);  // -0 * 0.8 + 2 * 0.6
  EXPECT_EQ(k.yaw_rate[0], 0.0);               // omega^1 = 0
  EXPECT_NEAR(k.yaw_rate[1], (kPi / 2 - std::atan2(4.0, 3.0)) / kDt, 1e-5);
}

TEST(VelocityKinematicsTest, FirstStepYawRateIsZeroWhateverTheta0) {
  // theta^0 = pi/2 but v^1 points along +x: omega^1 is still 0, while the
  // lateral velocity is measured against theta^0 (a pure sideways step of -1
  // m/s).
  const auto k = ComputeVelocityKinematics({{1.0, 0.0}}, kPi / 2, kDt);
  EXPECT_EQ(k.yaw_rate[0], 0.0);
  EXPECT_NEAR(k.lateral[0], -1.0, 1e-12);
  EXPECT_NEAR(k.heading[0], 0.0, 1e-12);
}

TEST(VelocityKinematicsTest, YawRateWrapsAcrossPi) {
  // From just below +pi to just above -pi: a small left turn of 2 atan(0.1),
  // not a full spin.
  const auto k = ComputeVelocityKinematics({{-1.0, 0.1}, {-1.0, -0.1}}, kPi, kDt);
  EXPECT_NEAR(k.heading[0], kPi - std::atan(0.1), 1e-6);
  EXPECT_NEAR(k.heading[1], -kPi + std::atan(0.1), 1e-6);
  EXPECT_NEAR(k.yaw_rate[1], 2.0 * std::atan(0.1) / kDt, 1e-5);
  // And the mirror image turns right.
  const auto m = ComputeVelocityKinematics({{-1.0, -0.1}, {-1.0, 0.1}}, kPi, kDt);
  EXPECT_NEAR(m.yaw_rate[1], -2.0 * std::atan(0.1) / kDt, 1e-5);
}

TEST(VelocityKinematicsTest, NinetyDegreeTurnInOneStepIsFlagged) {
  const auto k = ComputeVelocityKinematics({{1.0, 0.0}, {0.0, 1.0}}, 0.0, kDt);
  EXPECT_NEAR(k.yaw_rate[1], (kPi / 2) / kDt, 1e-5);  // 3.93 rad/s
  EXPECT_NEAR(k.lateral[1], 1.0, 1e-12);              // sideways against theta^1
  const KinematicViolationCounts c = CountKinematicViolations(k, {});
  EXPECT_EQ(c.steps, 2);
  EXPECT_EQ(c.yaw_rate, 1);  // 3.93 > 1.2
  EXPECT_EQ(c.lateral, 1);   // 1.0 > 0.15
  EXPECT_EQ(c.speed, 0);
  EXPECT_FALSE(c.feasible());
  EXPECT_NEAR(c.max_yaw_rate, 3.9269908, 1e-5);
}

TEST(VelocityKinematicsTest, ViolationCountsAndMaxima) {
  // Straight along +x: speeds 1, 3.5 (too fast), 2; then a gentle 0.1 rad turn
  // at 2 m/s: omega = 0.25 rad/s (fine), lateral = 2 sin(0.1) = 0.1997 (>
  // 0.15).
  const double a = 0.1;
  const auto k = ComputeVelocityKinematics(
      {{1.0, 0.0}, {3.5, 0.0}, {2.0, 0.0}, {2 * std::cos(a), 2 * std::sin(a)}}, 0.0, kDt);
  const KinematicLimits limits;  // v_max 3.0, v_lat_max 0.15, omega_max 1.2
  const KinematicViolationCounts c = CountKinematicViolations(k, limits);
  EXPECT_EQ(c.steps, 4);
  EXPECT_EQ(c.speed, 1);
  EXPECT_EQ(c.lateral, 1);
  EXPECT_EQ(c.yaw_rate, 0);
  EXPECT_DOUBLE_EQ(c.max_speed, 3.5);
  EXPECT_NEAR(c.max_lateral, 2 * std::sin(a), 1e-5);
  EXPECT_NEAR(c.max_yaw_rate, a / kDt, 1e-5);
  // A straight, slow plan is feasible.
  EXPECT_TRUE(
      CountKinematicViolations(ComputeVelocityKinematics({{1, 0}, {1, 0}}, 0.0, kDt), limits)
          .feasible());
}

TEST(VelocityKinematicsTest, EmptySequence) {
  const auto k = ComputeVelocityKinematics({}, 0.3, kDt);
  EXPECT_TRUE(k.heading.empty());
  EXPECT_EQ(CountKinematicViolations(k, {}).steps, 0);
}

TEST(VelocityKinematicsTest, WrapAngleRange) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);  // (-pi, pi]
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(WrapAngle(-2 * kPi - 0.1), -0.1, 1e-12);
}

TEST(VelocityKinematicsTest, RejectsBadInput) {
  EXPECT_THROW(ComputeVelocityKinematics({{1, 0}}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeVelocityKinematics({{1, 0}}, 0.0, -0.4), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ComputeVelocityKinematics({{1, 0}, {nan, 0}}, 0.0, kDt), std::invalid_argument);
  EXPECT_THROW(ComputeVelocityKinematics({{1, 0}}, nan, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace sage
