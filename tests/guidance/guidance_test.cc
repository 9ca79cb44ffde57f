// GuidedCorrection: robot-only, clipped, speed-capped steps that lower the energy; entities and
// padding untouched bit for bit; disabled guidance is the identity.
#include "sage_core/guidance/guidance.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/guidance/energy_test_util.h"

namespace sage::testing {
namespace {

constexpr double kScale = 2.0;  // velocity_scale: s_hat = v / 2

torch::Tensor JointState(const TestScene& s) {
  return torch::cat({s.robot_vel, s.entity_vel}, 1) / kScale;
}

// Per-robot L2 norms of the [T, 2] blocks of x ([N, R, T, 2]).
torch::Tensor BlockNorms(const torch::Tensor& x) { return x.pow(2).sum({2, 3}).sqrt(); }

// dJ/ds_hat of the robot block, straight from ComputeEnergy (no clipping).
torch::Tensor RawRobotGradient(const TestScene& s, const EnergyWeights& w) {
  torch::Tensor x = JointState(s).requires_grad_(true);
  const int64_t r = s.robot_vel.size(1);
  const int64_t a = x.size(1);
  const torch::Tensor total =
      ComputeEnergy(s.context, x.slice(1, 0, r) * kScale, x.slice(1, r, a) * kScale, w).total.sum();
  return torch::autograd::grad({total}, {x})[0].slice(1, 0, r);
}

SafetyProfile SimProfile() { return SafetyProfile(); }  // d_safe 0.3, v_max 3

// A robot driving at 1 m/s along +x towards its goal (4.8, 0) with a pedestrian standing in its
// path at (2.4, 0.05), and a second robot crossing it; dt 0.4, 12 steps.
TestScene CollisionCourse() {
  const std::vector<std::array<double, 2>> east(12, {1.0, 0.0});
  const std::vector<std::array<double, 2>> north(12, {0.0, 0.8});
  const std::vector<std::array<double, 2>> still(12, {0.0, 0.0});
  const std::vector<std::array<double, 2>> west(12, {-0.5, 0.1});
  return MakeScene(
      {{0.0, 0.0, 0.0, 4.8, 0.0, 0.39, east}, {3.0, -2.0, 1.57, 3.0, 2.84, 0.39, north}},
      {{2.4, 0.05, 0.35, 2.0, 1.0, still}, {5.0, 1.0, 0.95, 2.6, 1.2, west}}, 12, 0.4,
      SimProfile());
}

double MinRobotEntityDistance(const TestScene& s, const torch::Tensor& joint) {
  const int64_t r = s.robot_vel.size(1);
  const torch::Tensor v = joint.slice(1, 0, r) * kScale;
  const torch::Tensor p = s.context.robot_p0.unsqueeze(2) + 0.4 * v.cumsum(2);
  const torch::Tensor e = s.context.entity_p0.unsqueeze(2) + 0.4 * s.entity_vel.cumsum(2);
  return (p.unsqueeze(2) - e.unsqueeze(1)).pow(2).sum(-1).sqrt().min().item<double>();
}

TEST(GuidanceTest, EntitiesBitIdenticalInputUntouchedRobotsMoved) {
  auto gen = at::detail::createCPUGenerator(7);
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const int64_t n = 3, r = 2, e = 3, t = 12;
  EnergyContext c;
  c.robot_p0 = torch::randn({n, r, 2}, gen, f32);
  c.robot_theta0 = torch::randn({n, r}, gen, f32);
  c.robot_goal = torch::randn({n, r, 2}, gen, f32) * 3;
  c.robot_radius = torch::full({n, r}, 0.39, f32);
  c.robot_mask = torch::ones({n, r}, torch::kBool);
  c.entity_p0 = torch::randn({n, e, 2}, gen, f32);
  c.entity_radius = torch::full({n, e}, 0.35, f32);
  c.entity_sigma = torch::full({n, e, 2}, 1.5, f32);
  c.entity_mask = torch::ones({n, e}, torch::kBool);
  c.entity_mask[2][1] = false;
  const torch::Tensor s_hat = torch::randn({n, r + e, t, 2}, gen, f32);
  const torch::Tensor before = s_hat.clone();

  const GuidanceResult g = GuidedCorrection(s_hat, kScale, c, GuidanceConfig());
  EXPECT_TRUE(torch::equal(s_hat, before));
  ASSERT_EQ(g.corrected.sizes(), s_hat.sizes());
  EXPECT_TRUE(torch::equal(g.corrected.slice(1, r), s_hat.slice(1, r)));
  EXPECT_FALSE(torch::equal(g.corrected.slice(1, 0, r), s_hat.slice(1, 0, r)));
  EXPECT_FALSE(g.corrected.requires_grad());
  ASSERT_EQ(g.energy.sizes(), torch::IntArrayRef({n}));
  const torch::Tensor j =
      ComputeEnergy(c, s_hat.slice(1, 0, r) * kScale, s_hat.slice(1, r) * kScale, EnergyWeights())
          .total;
  EXPECT_TRUE(torch::allclose(g.energy, j));
}

// lambda = 1 and loose step / speed bounds: the step is the gradient scaled to norm grad_clip.
TEST(GuidanceTest, GradientClippedTrajectoryWise) {
  const TestScene s = CollisionCourse();
  GuidanceConfig config;
  config.lambda = 1.0;
  config.grad_clip = 1.0;
  config.step_clip = 1e9;
  config.speed_cap_factor = 1e9;
  const torch::Tensor joint = JointState(s);
  const torch::Tensor raw = RawRobotGradient(s, config.weights);
  const torch::Tensor raw_norm = BlockNorms(raw);
  ASSERT_GT(raw_norm.min().item<double>(), 1.0);  // the clip is active for both robots
  const GuidanceResult g = GuidedCorrection(joint, kScale, s.context, config);
  const torch::Tensor delta = joint.slice(1, 0, 2) - g.corrected.slice(1, 0, 2);
  EXPECT_TRUE(torch::allclose(BlockNorms(delta), torch::ones({1, 2}, torch::kFloat64), 1e-9, 1e-9));
  const torch::Tensor direction = raw / raw_norm.unsqueeze(-1).unsqueeze(-1);
  EXPECT_TRUE(torch::allclose(delta, direction, 1e-9, 1e-9));
}

// Defaults (lambda 0.05, grad clip 1) with a step clip of 0.01: each robot moves by exactly 0.01.
TEST(GuidanceTest, StepClippedTrajectoryWise) {
  const TestScene s = CollisionCourse();
  GuidanceConfig config;
  config.step_clip = 0.01;
  const torch::Tensor joint = JointState(s);
  const GuidanceResult g = GuidedCorrection(joint, kScale, s.context, config);
  const torch::Tensor delta = joint.slice(1, 0, 2) - g.corrected.slice(1, 0, 2);
  EXPECT_TRUE(
      torch::allclose(BlockNorms(delta), torch::full({1, 2}, 0.01, torch::kFloat64), 1e-9, 1e-12));
  // With the default step clip (0.05 = lambda * grad_clip) the bound holds too.
  const GuidanceResult d = GuidedCorrection(joint, kScale, s.context, GuidanceConfig());
  const torch::Tensor step = joint.slice(1, 0, 2) - d.corrected.slice(1, 0, 2);
  EXPECT_LE(BlockNorms(step).max().item<double>(), 0.05 + 1e-12);
}

// Bounds far away: the step is exactly lambda times the raw gradient.
TEST(GuidanceTest, UnclippedStepIsLambdaTimesGradient) {
  const TestScene s = CollisionCourse();
  GuidanceConfig config;
  config.lambda = 1e-3;
  config.grad_clip = 1e9;
  config.step_clip = 1e9;
  const torch::Tensor joint = JointState(s);
  const torch::Tensor raw = RawRobotGradient(s, config.weights);
  const GuidanceResult g = GuidedCorrection(joint, kScale, s.context, config);
  EXPECT_TRUE(
      torch::allclose(joint.slice(1, 0, 2) - g.corrected.slice(1, 0, 2), 1e-3 * raw, 1e-9, 1e-12));
}

// Pi_vel: v_max 3, factor 1.25 -> 3.75 m/s. A 5 m/s step is scaled down to 3.75 m/s along its
// direction (3, 4)/5; a 1 m/s step is untouched; a padding robot is never touched.
TEST(GuidanceTest, SpeedCapAppliedInMetresPerSecond) {
  std::vector<std::array<double, 2>> fast(3, {3.0, 4.0});
  fast[1] = {0.6, 0.8};
  TestRobot pad{0.0, 0.0, 0.0, 0.0, 0.0, 0.39, fast, false};
  const TestScene s =
      MakeScene({{0.0, 0.0, 0.0, 0.0, 0.0, 0.39, fast}, pad},
                {{50.0, 50.0, 0.35, 2.0, 1.0, {{0, 0}, {0, 0}, {0, 0}}}}, 3, 0.4, SimProfile());
  GuidanceConfig config;
  config.lambda = 0.0;  // isolate Pi_vel
  const torch::Tensor joint = JointState(s);
  const GuidanceResult g = GuidedCorrection(joint, kScale, s.context, config);
  const torch::Tensor v = g.corrected[0][0] * kScale;  // [T, 2] in m/s
  EXPECT_NEAR(v[0][0].item<double>(), 3.75 * 0.6, 1e-12);
  EXPECT_NEAR(v[0][1].item<double>(), 3.75 * 0.8, 1e-12);
  EXPECT_NEAR(v[2].norm().item<double>(), 3.75, 1e-12);
  EXPECT_TRUE(torch::equal(g.corrected[0][0][1], joint[0][0][1]));
  EXPECT_TRUE(torch::equal(g.corrected[0][1], joint[0][1]));  // padding robot
  // With guidance on, every corrected real robot step is within the cap.
  const GuidanceResult on = GuidedCorrection(joint, kScale, s.context, GuidanceConfig());
  EXPECT_LE((on.corrected[0][0] * kScale).norm(2, -1).max().item<double>(), 3.75 + 1e-12);
}

// Robot 0 drives straight into a standing pedestrian: one default step lowers J and J_col, and
// repeated steps keep lowering J and open up the minimum separation.
TEST(GuidanceTest, LowersEnergyOnCollisionCourse) {
  const TestScene s = CollisionCourse();
  const GuidanceConfig config;
  torch::Tensor joint = JointState(s);
  auto energy = [&](const torch::Tensor& x) {
    return ComputeEnergy(s.context, x.slice(1, 0, 2) * kScale, x.slice(1, 2) * kScale,
                         config.weights);
  };
  const EnergyTerms before = energy(joint);
  const double d_before = MinRobotEntityDistance(s, joint);
  const GuidanceResult one = GuidedCorrection(joint, kScale, s.context, config);
  EXPECT_DOUBLE_EQ(one.energy.item<double>(), before.total.item<double>());
  const EnergyTerms after = energy(one.corrected);
  EXPECT_LT(after.total.item<double>(), before.total.item<double>());
  EXPECT_LT(after.col.item<double>(), before.col.item<double>());
  double last = before.total.item<double>();
  for (int k = 0; k < 10; ++k) {
    joint = GuidedCorrection(joint, kScale, s.context, config).corrected;
    const double now = energy(joint).total.item<double>();
    EXPECT_LT(now, last) << "step " << k;
    last = now;
  }
  EXPECT_GT(MinRobotEntityDistance(s, joint), d_before + 0.05);
}

TEST(GuidanceTest, DisabledIsIdentity) {
  const TestScene s = CollisionCourse();
  GuidanceConfig config;
  config.enabled = false;
  const torch::Tensor joint = JointState(s);
  const GuidanceResult g = GuidedCorrection(joint, kScale, s.context, config);
  EXPECT_TRUE(torch::equal(g.corrected, joint));
  const double j =
      ComputeEnergy(s.context, s.robot_vel, s.entity_vel, config.weights).total.item<double>();
  EXPECT_NEAR(g.energy.item<double>(), j, 1e-12);
}

// The sampler runs under NoGradGuard: the correction still differentiates, gives the same result,
// and leaves grad mode as it found it.
TEST(GuidanceTest, WorksUnderNoGradGuard) {
  const TestScene s = CollisionCourse();
  const torch::Tensor joint = JointState(s);
  const GuidanceResult plain = GuidedCorrection(joint, kScale, s.context, GuidanceConfig());
  torch::NoGradGuard no_grad;
  const GuidanceResult guarded = GuidedCorrection(joint, kScale, s.context, GuidanceConfig());
  EXPECT_FALSE(torch::GradMode::is_enabled());
  EXPECT_TRUE(torch::equal(plain.corrected, guarded.corrected));
  EXPECT_FALSE(torch::equal(guarded.corrected, joint));
}

TEST(GuidanceTest, RejectsMismatchedLayout) {
  const TestScene s = CollisionCourse();
  EXPECT_THROW(GuidedCorrection(JointState(s).slice(1, 0, 3), kScale, s.context, GuidanceConfig()),
               std::invalid_argument);
  EXPECT_THROW(GuidedCorrection(JointState(s), 0.0, s.context, GuidanceConfig()),
               std::invalid_argument);
}

}  // namespace
}  // namespace sage::testing
