#include "sage_core/sim/unicycle_expert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "controllers/velocity_kinematics.h"

namespace sage {
namespace {

TEST(UnicycleExpert, ArcIntegrationIsExact) {
  UnicycleState s;
  s.position = {1.0, 2.0};
  s.yaw = 0.3;
  // A quarter circle of radius 2 (v = 1, omega = 0.5, t = pi).
  const UnicycleState e = AdvanceUnicycle(s, {1.0, 0.5}, M_PI);
  const Eigen::Vector2d centre = s.position + 2.0 * Eigen::Vector2d(-std::sin(0.3), std::cos(0.3));
  EXPECT_NEAR((e.position - centre).norm(), 2.0, 1e-12);
  EXPECT_NEAR(e.yaw, 0.3 + 0.5 * M_PI, 1e-12);
  // Opposite point of the circle after a half turn.
  const UnicycleState h = AdvanceUnicycle(s, {1.0, 0.5}, 2.0 * M_PI);
  EXPECT_NEAR((h.position - (2.0 * centre - s.position)).norm(), 0.0, 1e-12);
  // Straight line.
  const UnicycleState l = AdvanceUnicycle(s, {2.0, 0.0}, 0.5);
  EXPECT_NEAR((l.position - (s.position + Eigen::Vector2d(std::cos(0.3), std::sin(0.3)))).norm(),
              0.0, 1e-12);
}

TEST(UnicycleExpert, AcceleratesFromRestWithinTheBound) {
  UnicycleExpertParams p;
  UnicycleState s;
  const UnicycleCommand c = ProjectToUnicycle(s, {1.2, 0.0}, {10.0, 0.0}, p);
  EXPECT_NEAR(c.v, p.accel * p.period, 1e-12);
  EXPECT_NEAR(c.omega, 0.0, 1e-12);
  // A target behind: turn at (safe) full rate while creeping at min_speed, never in place.
  const UnicycleCommand back = ProjectToUnicycle(s, {-1.0, 0.01}, {-10.0, 0.0}, p);
  EXPECT_NEAR(back.v, p.min_speed, 1e-12);
  EXPECT_NEAR(back.omega, p.safety * p.omega_max, 1e-12);
}

TEST(UnicycleExpert, StopsForGoodOnArrival) {
  UnicycleExpertParams p;
  UnicycleState s;
  s.position = {0.1, 0.05};
  s.speed = 0.3;
  const UnicycleCommand c = ProjectToUnicycle(s, {1.0, 0.0}, {0.0, 0.0}, p);
  EXPECT_TRUE(s.arrived);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.omega, 0.0);
}

// Random desired velocities: the recorded 0.4 s chords always satisfy SPEC section 3 limits.
TEST(UnicycleExpert, RecordedChordsAreKinematicallyFeasible) {
  UnicycleExpertParams p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> speed(0.0, 3.5);
  for (int run = 0; run < 50; ++run) {
    UnicycleState s;
    s.yaw = angle(rng);
    std::vector<Eigen::Vector2d> points = {s.position};
    Eigen::Vector2d desired =
        speed(rng) * Eigen::Vector2d(std::cos(angle(rng)), std::sin(angle(rng)));
    for (int k = 0; k < 60; ++k) {
      if (k % 5 == 0) {
        desired = speed(rng) * Eigen::Vector2d(std::cos(angle(rng)), std::sin(angle(rng)));
      }
      const UnicycleCommand c = ProjectToUnicycle(s, desired, {1e6, 1e6}, p);
      s = AdvanceUnicycle(s, c, p.period);
      points.push_back(s.position);
    }
    // Chord velocities from the second interval on (theta^0 = the first chord's heading).
    std::vector<Eigen::Vector2d> v;
    for (size_t i = 2; i < points.size(); ++i) v.push_back((points[i] - points[i - 1]) / p.period);
    const Eigen::Vector2d v0 = (points[1] - points[0]) / p.period;
    const double theta0 = std::atan2(v0.y(), v0.x() + kHeadingEpsilon);
    const auto counts = CountKinematicViolations(ComputeVelocityKinematics(v, theta0, p.period),
                                                 KinematicLimits{3.0, 0.15, 1.2});
    EXPECT_TRUE(counts.feasible()) << "run " << run << ": speed " << counts.max_speed << " lateral "
                                   << counts.max_lateral << " yaw rate " << counts.max_yaw_rate;
    // The first step's yaw rate is not charged by the convention: check it here.
    EXPECT_LE(std::abs(WrapAngle(std::atan2(v[0].y(), v[0].x() + kHeadingEpsilon) - theta0)),
              1.2 * p.period + 1e-9);
  }
}

}  // namespace
}  // namespace sage
