// The hand-written energy gradient against ComputeEnergy and its autograd gradient, on random
// batched scenes with every kind of padding, and GuidedCorrection with either gradient.
#include "sage_core/guidance/energy_gradient.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "energy_test_util.h"
#include "sage_core/guidance/guidance.h"

namespace sage::testing {
namespace {

// N rows of R robots and E entities over T steps, drawn so that every term is active somewhere:
// agents within a few metres, speeds over v_max and v_lat_max, sharp turns, robots near and
// inside walls. Row 1 pads its last robot and entity (with NaN velocities); entity 0 misses a
// step; rows carry 0, 1 or 3 obstacles.
struct RandomScene {
  EnergyContext context;
  torch::Tensor robot_vel, entity_vel;
};

RandomScene MakeRandomScene(uint32_t seed, int64_t n = 5, int64_t r = 3, int64_t e = 6,
                            int64_t t = 12) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), vel(-2.5, 2.5), unit(0.0, 1.0);
  const auto f64 = torch::kFloat64;
  RandomScene s;
  EnergyContext& c = s.context;
  const auto fill = [&](torch::Tensor x, std::uniform_real_distribution<double>& d) {
    double* p = x.data_ptr<double>();
    for (int64_t i = 0; i < x.numel(); ++i) p[i] = d(rng);
    return x;
  };
  c.robot_p0 = fill(torch::empty({n, r, 2}, f64), pos);
  c.robot_theta0 = fill(torch::empty({n, r}, f64), vel);
  c.robot_goal = fill(torch::empty({n, r, 2}, f64), pos);
  c.robot_radius = 0.2 + 0.3 * fill(torch::empty({n, r}, f64), unit);
  c.robot_mask = torch::ones({n, r}, torch::kBool);
  c.entity_p0 = fill(torch::empty({n, e, 2}, f64), pos);
  c.entity_radius = 0.2 + 0.5 * fill(torch::empty({n, e}, f64), unit);
  c.entity_sigma = 0.5 + 2.0 * fill(torch::empty({n, e, 2}, f64), unit);
  c.entity_mask = torch::ones({n, e}, torch::kBool);
  c.entity_step_mask = torch::ones({n, e, t}, torch::kBool);
  c.entity_step_mask.index_put_({torch::indexing::Slice(), 0, t / 2}, false);
  s.robot_vel = fill(torch::empty({n, r, t, 2}, f64), vel);
  s.entity_vel = fill(torch::empty({n, e, t, 2}, f64), vel) * 0.5;
  if (n > 1) {
    c.robot_mask[1][r - 1] = false;
    c.entity_mask[1][e - 1] = false;
    s.robot_vel[1][r - 1] = std::numeric_limits<double>::quiet_NaN();
    s.entity_vel[1][e - 1] = std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<std::vector<Obstacle>> obstacles(n);
  for (int64_t row = 0; row < n; ++row) {
    const int count = static_cast<int>(row % 3 == 0 ? 0 : row % 3 == 1 ? 1 : 3);
    for (int k = 0; k < count; ++k) {
      obstacles[row].push_back(k == 2 ? CylinderObstacle(pos(rng), pos(rng), 0.5 + unit(rng))
                                      : BoxObstacle(pos(rng), pos(rng), 0.2 + 2.0 * unit(rng),
                                                    0.1 + unit(rng), vel(rng)));
    }
  }
  SetObstacles(c, obstacles, f64);
  c.profile = *ProfileByName("sim");
  c.dt = 0.4;
  return s;
}

// The autograd gradient of sum_rows J with respect to the robots' velocities.
torch::Tensor AutogradGradient(const RandomScene& s, const EnergyWeights& w,
                               torch::ScalarType dtype) {
  torch::Tensor rv = s.robot_vel.to(dtype).clone().requires_grad_(true);
  const torch::Tensor total = ComputeEnergy(s.context, rv, s.entity_vel.to(dtype), w).total.sum();
  torch::Tensor g = torch::autograd::grad({total}, {rv}, {}, false, false, true)[0];
  return g.defined() ? g : torch::zeros_like(rv);
}

TEST(EnergyGradientTest, EqualsComputeEnergyAndItsAutogradGradientTermByTerm) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const RandomScene s = MakeRandomScene(seed);
    for (int term = 0; term <= 5; ++term) {  // 5: every term at its weight
      SCOPED_TRACE("seed " + std::to_string(seed) + " term " + std::to_string(term));
      const EnergyWeights w = term < 5 ? OnlyTerm(term) : EnergyWeights{};
      const EnergyGradient hand = ComputeEnergyGradient(s.context, s.robot_vel, s.entity_vel, w);
      const torch::Tensor energy = ComputeEnergy(s.context, s.robot_vel, s.entity_vel, w).total;
      const torch::Tensor grad = AutogradGradient(s, w, torch::kFloat64);
      ASSERT_TRUE(torch::isfinite(hand.robot_grad).all().item<bool>());
      EXPECT_TRUE(torch::allclose(hand.total, energy, 1e-10, 1e-10)) << hand.total << energy;
      EXPECT_TRUE(torch::allclose(hand.robot_grad, grad, 1e-9, 1e-9))
          << (hand.robot_grad - grad).abs().max().item<double>();
      // The scenes are drawn so that every term is at work somewhere.
      EXPECT_GT(grad.abs().max().item<double>(), 1e-3);
      // Padding robots get exactly nothing.
      EXPECT_EQ(hand.robot_grad[1][2].abs().max().item<double>(), 0.0);
    }
  }
}

TEST(EnergyGradientTest, FloatInputsGiveFloatResultsWithinRounding) {
  const RandomScene s = MakeRandomScene(7);
  const EnergyWeights w;
  const EnergyGradient hand = ComputeEnergyGradient(s.context, s.robot_vel.to(torch::kFloat32),
                                                    s.entity_vel.to(torch::kFloat32), w);
  EXPECT_EQ(hand.total.scalar_type(), torch::kFloat32);
  EXPECT_EQ(hand.robot_grad.scalar_type(), torch::kFloat32);
  const torch::Tensor grad = AutogradGradient(s, w, torch::kFloat32);
  EXPECT_TRUE(torch::allclose(hand.robot_grad, grad, 1e-4, 1e-4))
      << (hand.robot_grad - grad).abs().max().item<float>();
}

TEST(EnergyGradientTest, FiniteAtZeroDistanceAndZeroSpeed) {
  RandomScene s = MakeRandomScene(11, 1, 2, 1, 3);
  s.robot_vel.zero_();
  s.entity_vel.zero_();
  s.context.robot_p0[0][1] = s.context.robot_p0[0][0];   // robots on top of each other
  s.context.entity_p0[0][0] = s.context.robot_p0[0][0];  // and of the entity
  const EnergyWeights w;
  const EnergyGradient hand = ComputeEnergyGradient(s.context, s.robot_vel, s.entity_vel, w);
  EXPECT_TRUE(torch::isfinite(hand.robot_grad).all().item<bool>());
  EXPECT_TRUE(
      torch::allclose(hand.robot_grad, AutogradGradient(s, w, torch::kFloat64), 1e-9, 1e-9));
}

TEST(EnergyGradientTest, GuidedCorrectionIsTheSameWithEitherGradient) {
  const RandomScene s = MakeRandomScene(5);
  const torch::Tensor s_hat =
      torch::nan_to_num(torch::cat({s.robot_vel, s.entity_vel}, 1)).to(torch::kFloat32) / 2.0;
  GuidanceConfig hand;
  hand.lambda = 0.2;
  GuidanceConfig autograd = hand;
  autograd.autograd = true;
  const GuidanceResult a = GuidedCorrection(s_hat, 2.0, s.context, hand);
  const GuidanceResult b = GuidedCorrection(s_hat, 2.0, s.context, autograd);
  EXPECT_TRUE(torch::allclose(a.energy, b.energy, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(a.corrected, b.corrected, 1e-5, 1e-6))
      << (a.corrected - b.corrected).abs().max().item<float>();
  EXPECT_GT((a.corrected - s_hat).abs().max().item<float>(), 1e-3);  // it did correct
}

TEST(EnergyGradientTest, RejectsMismatchedShapes) {
  const RandomScene s = MakeRandomScene(3);
  const EnergyWeights w;
  EXPECT_THROW(ComputeEnergyGradient(s.context, s.robot_vel.select(0, 0), s.entity_vel, w),
               std::invalid_argument);
  EXPECT_THROW(ComputeEnergyGradient(s.context, s.robot_vel, s.entity_vel.slice(2, 0, 5), w),
               std::invalid_argument);
  EnergyContext c = s.context;
  c.robot_goal = c.robot_goal.slice(1, 0, 2);
  EXPECT_THROW(ComputeEnergyGradient(c, s.robot_vel, s.entity_vel, w), std::invalid_argument);
}

}  // namespace
}  // namespace sage::testing
