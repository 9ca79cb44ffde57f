// ComputeEnergy against hand-computed values, finite differences, the forward
// half-plane, the angle wrap, masking and batching.
#include "sage_core/guidance/energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "tests/guidance/energy_test_util.h"

namespace sage::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

SafetyProfile HandProfile() {
  SafetyProfile p;
  p.d_safe = 0.3;
  p.v_max = 1.5;
  p.v_lat_max = 0.15;
  p.omega_max = 1.2;
  return p;
}

// The two-robot, two-entity, two-step scene of the hand computations (dt =
// 0.5):
//   R0: p0 (0, 0), theta0 0, goal (2, 0.5), v (1, 0), (0.5, 1)  -> p (0.5, 0),
//   (0.75, 0.5) R1: p0 (0, -1), theta0 pi/2, goal (3, -1), v (2, 0), (2, 0)  ->
//   p (1, -1), (2, -1) E0 (PHA, r 0.25, sigma 2 x 1):   p0 (2, 0), v (0, 0),
//   (-1, 0) -> p (2, 0), (1.5, 0) E1 (HNAA, r 0.5, sigma 2.6 x 1.2): p0 (0, 1),
//   standing        -> p (0, 1), (0, 1)
// Robot radii 0.3, d_safe 0.3: margins R-E0 0.85, R-E1 1.1, R-R 0.9.
TestScene HandScene() {
  std::vector<TestRobot> robots = {
      {0.0, 0.0, 0.0, 2.0, 0.5, 0.3, {{1.0, 0.0}, {0.5, 1.0}}},
      {0.0, -1.0, kPi / 2, 3.0, -1.0, 0.3, {{2.0, 0.0}, {2.0, 0.0}}},
  };
  std::vector<TestEntity> entities = {
      {2.0, 0.0, 0.25, 2.0, 1.0, {{0.0, 0.0}, {-1.0, 0.0}}},
      {0.0, 1.0, 0.5, 2.6, 1.2, {{0.0, 0.0}, {0.0, 0.0}}},
  };
  return MakeScene(robots, entities, 2, 0.5, HandProfile());
}

EnergyWeights HandWeights() {
  EnergyWeights w;  // SPEC defaults (2.0, 1.0, 0.1, 0.3), sigma_col 0.8
  w.w_r2r = 1.5;
  return w;
}

// exp(-d^2 / (2 sigma_col^2)) with 2 sigma_col^2 = 1.28.
double Gauss(double d2) { return std::exp(-d2 / 1.28); }

// J_col by hand. Robot-entity squared distances:
//   t1: R0-E0 (1.5, 0) 2.25; R0-E1 (-0.5, 1) 1.25; R1-E0 (1, 1) 2; R1-E1 (-1,
//   2) 5 t2: R0-E0 (0.75, -0.5) 0.8125; R0-E1 (-0.75, 0.5) 0.8125; R1-E0 (-0.5,
//   1) 1.25; R1-E1 (-2, 2) 8
// Only R0-E1 at t2 is inside its margin: d = sqrt(0.8125) = 0.9014 < 1.1, hinge
// (1.1 - 0.9014)^2 (R0-E0 at t2 is 0.9014 > 0.85; R0-E1 at t1 is 1.118 > 1.1).
// Robot-robot: t1 (0.5, 0)-(1, -1) 1.25; t2 (0.75, 0.5)-(2, -1) 1.5625 + 2.25
// = 3.8125 (no hinge).
double HandCol() {
  const double r2e = Gauss(2.25) + Gauss(1.25) + Gauss(2.0) + Gauss(5.0) + Gauss(0.8125) +
                     Gauss(0.8125) + Gauss(1.25) + Gauss(8.0) +
                     std::pow(1.1 - std::sqrt(0.8125), 2);
  const double r2r = Gauss(1.25) + Gauss(3.8125);
  return r2e + 1.5 * r2r;
}

// J_soc by hand. Headings: R0 0 at t1, atan2(1, 0.5) at t2 (unit heading (1,
// 2)/sqrt5); R1 0.
//   t1 R0 (0.5, 0): E0 at (1.5, 0) ahead -> exp(-(1.5/2)^2) = exp(-0.5625); E1
//   at (-0.5, 1) behind. t1 R1 (1, -1):  E0 at (1, 1) -> exp(-((1/2)^2 +
//   (1/1)^2)) = exp(-1.25); E1 (-1, 2) behind. t2 R0 (0.75, 0.5): E0 at (0.75,
//   -0.5): d_lon (0.75 - 1)/sqrt5 < 0, behind;
//      E1 at (-0.75, 0.5): d_lon (-0.75 + 1)/sqrt5 = 0.25/sqrt5, d_lat (1.5 +
//      0.5)/sqrt5 = 2/sqrt5
//      -> exp(-(0.0125/2.6^2 + 0.8/1.2^2)).
//   t2 R1 (2, -1): E0 (-0.5, 1) and E1 (-2, 2) both behind.
double HandSoc() {
  return std::exp(-0.5625) + std::exp(-1.25) + std::exp(-(0.0125 / 6.76 + 0.8 / 1.44));
}

// J_kin by hand (v_max 1.5, v_lat_max 0.15, omega_max 1.2, dt 0.5):
//   R0 t1: |v| 1, v_lat = -1 sin0 + 0 cos0 = 0, omega^1 = 0            -> 0
//   R0 t2: |v| 1.118, v_lat = -0.5 sin0 + 1 cos0 = 1 -> (1 - 0.15)^2 = 0.7225;
//          omega = atan2(1, 0.5) / 0.5 = 2.2143 -> (2.2143 - 1.2)^2
//   R1 t1: |v| 2 -> (2 - 1.5)^2 = 0.25; v_lat = -2 sin(pi/2) = -2 -> (2 -
//   0.15)^2 = 3.4225 R1 t2: |v| 2 -> 0.25; v_lat = -2 sin0 = 0; omega 0
double HandKin() {
  const double omega = std::atan2(1.0, 0.5 + kHeadingEpsilon) / 0.5;
  return 0.7225 + std::pow(omega - 1.2, 2) + 0.25 + 3.4225 + 0.25;
}

// J_goal: R0 (0.75, 0.5) vs (2, 0.5) -> 1.25^2 = 1.5625; R1 (2, -1) vs (3, -1)
// -> 1.
double HandGoal() { return 1.5625 + 1.0; }

// The hand values are the eps -> 0 limits: the heading epsilon (1e-6) turns headings by up to
// 2e-6 rad and the norm floor moves distances by up to 1e-9, hence tolerances of 1e-6.
constexpr double kTol = 1e-6;

TEST(EnergyTest, EachTermMatchesHandComputation) {
  const TestScene s = HandScene();
  const EnergyTerms terms = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, HandWeights());
  ASSERT_EQ(terms.total.sizes(), torch::IntArrayRef({1}));
  EXPECT_NEAR(Scalar(terms.col), HandCol(), kTol);
  EXPECT_NEAR(Scalar(terms.soc), HandSoc(), kTol);
  EXPECT_NEAR(Scalar(terms.kin), HandKin(), kTol);
  EXPECT_NEAR(Scalar(terms.goal), HandGoal(), 1e-12);
  const double total = 2.0 * HandCol() + 1.0 * HandSoc() + 0.1 * HandKin() + 0.3 * HandGoal();
  EXPECT_NEAR(Scalar(terms.total), total, kTol);
}

TEST(EnergyTest, EveryTermIsASwitch) {
  const TestScene s = HandScene();
  const double hand[4] = {HandCol(), HandSoc(), HandKin(), HandGoal()};
  const double weight[4] = {2.0, 1.0, 0.1, 0.3};
  for (int term = 0; term < 4; ++term) {
    EnergyWeights w = OnlyTerm(term);
    w.w_r2r = 1.5;
    const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, w);
    EXPECT_NEAR(Scalar(t.total), weight[term] * hand[term], kTol) << "term " << term;
    const double values[4] = {Scalar(t.col), Scalar(t.soc), Scalar(t.kin), Scalar(t.goal)};
    for (int other = 0; other < 4; ++other) {
      if (other != term) {
        EXPECT_EQ(values[other], 0.0) << "term " << term << " other " << other;
      }
    }
  }
  EnergyWeights no_r2r = HandWeights();
  no_r2r.use_r2r = false;
  const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, no_r2r);
  EXPECT_NEAR(Scalar(t.col), HandCol() - 1.5 * (Gauss(1.25) + Gauss(3.8125)), kTol);
}

// Two robots 0.5 apart at t1 (margin 0.9), a third far away: each unordered
// pair once.
//   R0 (0, 0) + 1 * (0.5, 0) = (0.5, 0); R1 (1.1, 0) + (-0.1, 0) = (1, 0); R2
//   (0, 50). J_col = w_r2r (exp(-0.25 / 1.28) + (0.9 - 0.5)^2) + the far pairs'
//   exp(-d^2/1.28) ~ 0.
TEST(EnergyTest, RobotRobotPairsCountedOnceWithHinge) {
  std::vector<TestRobot> robots = {
      {0.0, 0.0, 0.0, 0.0, 0.0, 0.3, {{0.5, 0.0}}},
      {1.1, 0.0, 0.0, 0.0, 0.0, 0.3, {{-0.1, 0.0}}},
      {0.0, 50.0, 0.0, 0.0, 0.0, 0.3, {{0.0, 0.0}}},
  };
  const TestScene s = MakeScene(robots, {}, 1, 1.0, HandProfile());
  EnergyWeights w = OnlyTerm(0);
  w.w_r2r = 1.5;
  const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, w);
  EXPECT_NEAR(Scalar(t.col), 1.5 * (Gauss(0.25) + 0.16), kTol);
  w.w_r2r = 1.0;
  EXPECT_NEAR(Scalar(ComputeEnergy(s.context, s.robot_vel, s.entity_vel, w).col),
              Gauss(0.25) + 0.16, kTol);
}

// Robot at p1 = (1, 0) heading +x (v = (1, 0), dt = 1); PHA sigmas (2, 1).
// Just in front, (1.01, 0.3): d_lon 0.01, d_lat 0.3 -> exp(-(0.005^2 + 0.09)).
// Just behind, (0.99, 0.3): d_lon -0.01 -> 0. Rotated: heading +y (v = (0, 1),
// p1 = (0, 1)); entity at (0.3, 1.01): d_lon 0.01, d_lat -0.3 -> the same
// value; at (0.3, 0.99) -> 0.
TEST(EnergyTest, ForwardHalfPlaneIndicator) {
  struct Case {
    double vx, vy, ex, ey, expected;
  };
  const double front = std::exp(-(0.005 * 0.005 + 0.09));
  const Case cases[] = {{1.0, 0.0, 1.01, 0.3, front},
                        {1.0, 0.0, 0.99, 0.3, 0.0},
                        {0.0, 1.0, 0.3, 1.01, front},
                        {0.0, 1.0, 0.3, 0.99, 0.0}};
  for (const Case& c : cases) {
    const TestScene s =
        MakeScene({{0.0, 0.0, 0.0, 0.0, 0.0, 0.3, {{c.vx, c.vy}}}},
                  {{c.ex, c.ey, 0.25, 2.0, 1.0, {{0.0, 0.0}}}}, 1, 1.0, HandProfile());
    const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, OnlyTerm(1));
    EXPECT_NEAR(Scalar(t.soc), c.expected, kTol) << c.vx << " " << c.vy << " " << c.ex;
  }
}

// Headings 3.0419 then -3.0419 (v (-1, 0.1), (-1, -0.1)): the raw difference
// -6.08 wraps to 2 pi - 6.08 = 0.199, omega = 0.199 / 0.5 = 0.40 < 1.2, no
// penalty (unwrapped it would be (12.17 - 1.2)^2 = 120). Speeds 1.005 < 1.5.
// theta0 = pi: v_lat^1 = 1 sin(pi) + 0.1 cos(pi) = -0.1, within 0.15. v_lat^2 =
// -(-1) sin(theta1) + (-0.1) cos(theta1) with sin = 0.1/sqrt(1.01), cos =
// -1/sqrt(1.01): 0.2/sqrt(1.01) = 0.199 -> (0.199 - 0.15)^2.
TEST(EnergyTest, HeadingDifferenceIsWrapped) {
  const TestScene s = MakeScene({{0.0, 0.0, kPi, 0.0, 0.0, 0.3, {{-1.0, 0.1}, {-1.0, -0.1}}}}, {},
                                2, 0.5, HandProfile());
  const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, OnlyTerm(2));
  EXPECT_NEAR(Scalar(t.kin), std::pow(0.2 / std::sqrt(1.01) - 0.15, 2), 1e-6);
}

// Gradient of J (each term alone, then the total) against central differences,
// in double.
TEST(EnergyTest, GradientMatchesCentralDifferences) {
  const TestScene s = HandScene();
  for (int term = 0; term < 5; ++term) {
    EnergyWeights w = term < 4 ? OnlyTerm(term) : HandWeights();
    w.w_r2r = 1.5;
    torch::Tensor rv = s.robot_vel.clone().requires_grad_(true);
    torch::Tensor ev = s.entity_vel.clone().requires_grad_(true);
    const torch::Tensor total = ComputeEnergy(s.context, rv, ev, w).total.sum();
    auto grads = torch::autograd::grad({total}, {rv, ev}, {}, false, false,
                                       /*allow_unused=*/true);
    for (int k = 0; k < 2; ++k) {
      if (!grads[k].defined()) grads[k] = torch::zeros_like(k == 0 ? rv : ev);
    }
    const std::function<double(const torch::Tensor&, const torch::Tensor&)> energy =
        [&](const torch::Tensor& r, const torch::Tensor& e) {
          return Scalar(ComputeEnergy(s.context, r, e, w).total.sum());
        };
    const double h = 1e-6;
    for (int which = 0; which < 2; ++which) {
      const torch::Tensor base = which == 0 ? s.robot_vel : s.entity_vel;
      const torch::Tensor flat_grad = grads[which].reshape({-1});
      double max_abs_grad = 0.0;
      for (int64_t k = 0; k < base.numel(); ++k) {
        torch::Tensor plus = base.clone();
        torch::Tensor minus = base.clone();
        plus.view({-1})[k] += h;
        minus.view({-1})[k] -= h;
        const double fd = which == 0
                              ? (energy(plus, s.entity_vel) - energy(minus, s.entity_vel)) / (2 * h)
                              : (energy(s.robot_vel, plus) - energy(s.robot_vel, minus)) / (2 * h);
        const double ad = flat_grad[k].item<double>();
        max_abs_grad = std::max(max_abs_grad, std::abs(ad));
        EXPECT_NEAR(ad, fd, 1e-6 * (1.0 + std::abs(fd)))
            << "term " << term << (which == 0 ? " robot" : " entity") << " element " << k;
      }
      // Every term moves the robots; goal and kinematics do not depend on the
      // entities.
      const bool entity_free = which == 1 && (term == 2 || term == 3);
      if (entity_free) {
        EXPECT_EQ(max_abs_grad, 0.0) << "term " << term;
      } else {
        EXPECT_GT(max_abs_grad, 1e-3) << "term " << term << " which " << which;
      }
    }
  }
}

// d = 0 (robot on top of an entity and of another robot) and a standing robot
// (|v| = 0): every gradient stays finite.
TEST(EnergyTest, GradientFiniteAtZeroDistanceAndZeroSpeed) {
  const TestScene s =
      MakeScene({{0.0, 0.0, 0.0, 1.0, 0.0, 0.3, {{0.0, 0.0}, {0.0, 0.0}}},
                 {0.0, 0.0, 0.0, 1.0, 0.0, 0.3, {{0.0, 0.0}, {0.0, 0.0}}}},
                {{0.0, 0.0, 0.25, 2.0, 1.0, {{0.0, 0.0}, {0.0, 0.0}}}}, 2, 0.4, HandProfile());
  torch::Tensor rv = s.robot_vel.clone().requires_grad_(true);
  torch::Tensor ev = s.entity_vel.clone().requires_grad_(true);
  const EnergyTerms t = ComputeEnergy(s.context, rv, ev, HandWeights());
  EXPECT_TRUE(std::isfinite(Scalar(t.total)));
  // Two hinges of (0.85 - sqrt(1e-9))^2 per step, plus the robot pair (0.9 -
  // ...)^2 times 1.5.
  EXPECT_NEAR(Scalar(t.col), 2 * (2 * (1.0 + 0.85 * 0.85) + 1.5 * (1.0 + 0.81)), 1e-3);
  const auto grads = torch::autograd::grad({t.total.sum()}, {rv, ev});
  EXPECT_TRUE(torch::isfinite(grads[0]).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(grads[1]).all().item<bool>());
}

// Padding robots and entities (mask false), even holding NaN, change nothing
// and get zero gradient; a row of nothing but padding has zero energy; rows are
// independent.
TEST(EnergyTest, PaddingChangesNothingAndRowsAreIndependent) {
  const TestScene base = HandScene();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TestRobot pad_robot{0.5, 0.0, 0.0, 9.0, 9.0, 0.3, {{1.0, 0.0}, {nan, 5.0}}, false};
  TestEntity pad_entity{0.5, 0.0, nan, 2.0, 1.0, {{nan, 0.0}, {0.0, 0.0}}, false};
  std::vector<TestRobot> robots = {
      {0.0, 0.0, 0.0, 2.0, 0.5, 0.3, {{1.0, 0.0}, {0.5, 1.0}}},
      pad_robot,
      {0.0, -1.0, kPi / 2, 3.0, -1.0, 0.3, {{2.0, 0.0}, {2.0, 0.0}}},
  };
  std::vector<TestEntity> entities = {
      pad_entity,
      {2.0, 0.0, 0.25, 2.0, 1.0, {{0.0, 0.0}, {-1.0, 0.0}}},
      {0.0, 1.0, 0.5, 2.6, 1.2, {{0.0, 0.0}, {0.0, 0.0}}},
  };
  const TestScene padded = MakeScene(robots, entities, 2, 0.5, HandProfile());
  // Row 1: the same agents, all of them padding.
  std::vector<TestRobot> all_pad_robots = robots;
  std::vector<TestEntity> all_pad_entities = entities;
  for (auto& b : all_pad_robots) b.real = false;
  for (auto& a : all_pad_entities) a.real = false;
  const TestScene empty = MakeScene(all_pad_robots, all_pad_entities, 2, 0.5, HandProfile());
  EnergyContext c = padded.context;
  const EnergyContext& c2 = empty.context;
  c.robot_p0 = torch::cat({c.robot_p0, c2.robot_p0});
  c.robot_theta0 = torch::cat({c.robot_theta0, c2.robot_theta0});
  c.robot_goal = torch::cat({c.robot_goal, c2.robot_goal});
  c.robot_radius = torch::cat({c.robot_radius, c2.robot_radius});
  c.robot_mask = torch::cat({c.robot_mask, c2.robot_mask});
  c.entity_p0 = torch::cat({c.entity_p0, c2.entity_p0});
  c.entity_radius = torch::cat({c.entity_radius, c2.entity_radius});
  c.entity_sigma = torch::cat({c.entity_sigma, c2.entity_sigma});
  c.entity_mask = torch::cat({c.entity_mask, c2.entity_mask});
  torch::Tensor rv = torch::cat({padded.robot_vel, empty.robot_vel}).requires_grad_(true);
  torch::Tensor ev = torch::cat({padded.entity_vel, empty.entity_vel}).requires_grad_(true);

  const EnergyTerms t = ComputeEnergy(c, rv, ev, HandWeights());
  ASSERT_EQ(t.total.sizes(), torch::IntArrayRef({2}));
  const EnergyTerms ref =
      ComputeEnergy(base.context, base.robot_vel, base.entity_vel, HandWeights());
  EXPECT_NEAR(t.col[0].item<double>(), Scalar(ref.col), 1e-12);
  EXPECT_NEAR(t.soc[0].item<double>(), Scalar(ref.soc), 1e-12);
  EXPECT_NEAR(t.kin[0].item<double>(), Scalar(ref.kin), 1e-12);
  EXPECT_NEAR(t.goal[0].item<double>(), Scalar(ref.goal), 1e-12);
  EXPECT_EQ(t.total[1].item<double>(), 0.0);

  const auto grads = torch::autograd::grad({t.total.sum()}, {rv, ev});
  torch::Tensor rb = base.robot_vel.clone().requires_grad_(true);
  torch::Tensor eb = base.entity_vel.clone().requires_grad_(true);
  const auto ref_grads = torch::autograd::grad(
      {ComputeEnergy(base.context, rb, eb, HandWeights()).total.sum()}, {rb, eb});
  EXPECT_TRUE(torch::allclose(grads[0][0][0], ref_grads[0][0][0], 1e-12, 1e-12));
  EXPECT_TRUE(torch::allclose(grads[0][0][2], ref_grads[0][0][1], 1e-12, 1e-12));
  EXPECT_TRUE(torch::allclose(grads[1][0][1], ref_grads[1][0][0], 1e-12, 1e-12));
  EXPECT_TRUE(torch::allclose(grads[1][0][2], ref_grads[1][0][1], 1e-12, 1e-12));
  EXPECT_TRUE(torch::equal(grads[0][0][1], torch::zeros({2, 2}, torch::kFloat64)));
  EXPECT_TRUE(torch::equal(grads[1][0][0], torch::zeros({2, 2}, torch::kFloat64)));
  EXPECT_TRUE(torch::equal(grads[0][1], torch::zeros({3, 2, 2}, torch::kFloat64)));
  EXPECT_TRUE(torch::equal(grads[1][1], torch::zeros({3, 2, 2}, torch::kFloat64)));
}

// Dropping E1 at t2 (a gap in a recorded future) removes exactly its t2 terms:
// collision Gauss(0.8125) + hinge (R0) and Gauss(8) (R1), and the social t2
// R0-E1 term.
TEST(EnergyTest, EntityStepMaskDropsPairTerms) {
  TestScene s = HandScene();
  s.context.entity_step_mask = torch::ones({1, 2, 2}, torch::kBool);
  s.context.entity_step_mask[0][1][1] = false;
  const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, HandWeights());
  EXPECT_NEAR(Scalar(t.col),
              HandCol() - Gauss(0.8125) - std::pow(1.1 - std::sqrt(0.8125), 2) - Gauss(8.0), kTol);
  EXPECT_NEAR(Scalar(t.soc), std::exp(-0.5625) + std::exp(-1.25), kTol);
  EXPECT_NEAR(Scalar(t.kin), HandKin(), kTol);
}

TEST(EnergyTest, FloatInputGivesFloatEnergy) {
  const TestScene s = HandScene();
  const EnergyTerms t = ComputeEnergy(s.context, s.robot_vel.to(torch::kFloat32),
                                      s.entity_vel.to(torch::kFloat32), HandWeights());
  EXPECT_EQ(t.total.scalar_type(), torch::kFloat32);
  const double total = 2.0 * HandCol() + HandSoc() + 0.1 * HandKin() + 0.3 * HandGoal();
  EXPECT_NEAR(Scalar(t.total), total, 1e-4);
}

TEST(EnergyTest, RejectsInconsistentShapes) {
  const TestScene s = HandScene();
  EXPECT_THROW(ComputeEnergy(s.context, s.robot_vel.slice(2, 0, 1), s.entity_vel, HandWeights()),
               std::invalid_argument);
  EnergyContext bad = s.context;
  bad.entity_sigma = torch::ones({1, 2}, torch::kFloat64);
  EXPECT_THROW(ComputeEnergy(bad, s.robot_vel, s.entity_vel, HandWeights()), std::invalid_argument);
}

}  // namespace
}  // namespace sage::testing
