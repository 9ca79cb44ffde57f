#include "sage_core/model/sampler.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model_test_util.h"
#include "sage_core/model/model_error.h"
#include "sage_core/model/synthetic_windows.h"

namespace sage {
namespace {

using testing::SmallConfig;

TEST(NoiseScheduleTest, CosineScheduleIsStatedAndAbarKIsSmallButNotZero) {
  const NoiseSchedule s(DiffusionConfig{});
  EXPECT_EQ(s.steps(), 100);
  EXPECT_DOUBLE_EQ(s.alpha_bar(0), 1.0);
  for (int k = 1; k <= 100; ++k) {
    EXPECT_LT(s.alpha_bar(k), s.alpha_bar(k - 1));
    EXPECT_LE(s.beta(k), 0.2 + 1e-15);
  }
  EXPECT_GT(s.alpha_bar(100), 1e-3);
  EXPECT_LT(s.alpha_bar(100), 5e-3);
  // Unclipped region: abar_k = f(k) / f(0), f(k) = cos^2((k/K + s)/(1 + s) pi/2).
  auto f = [](double k) {
    const double c = std::cos((k / 100.0 + 0.008) / 1.008 * std::acos(-1.0) / 2.0);
    return c * c;
  };
  EXPECT_NEAR(s.alpha_bar(50), f(50) / f(0), 1e-12);
  DiffusionConfig linear;
  linear.schedule = "linear";
  linear.beta_max = 0.05;
  const NoiseSchedule l(linear);
  EXPECT_NEAR(l.beta(1), 1e-4, 1e-15);
  EXPECT_NEAR(l.beta(100), 0.05, 1e-15);
}

TEST(SamplerTest, ReverseLevelsFollowTheStride) {
  EXPECT_EQ(ReverseLevels(100, 10), (std::vector<int>{100, 90, 80, 70, 60, 50, 40, 30, 20, 10}));
  EXPECT_EQ(ReverseLevels(100, 30), (std::vector<int>{100, 70, 40, 10}));
  EXPECT_EQ(ReverseLevels(100, 1).size(), 100u);
}

class SamplerFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(21);
    model_ = SageModel(SmallConfig());
    SyntheticOptions options;
    options.num_windows = 2;
    options.robots = 2;
    options.entities = 3;
    windows_ = MakeSyntheticWindows(options);
    SceneBatchOptions batch_options;
    batch_options.with_energy = true;
    batch_ = BuildSceneBatch({&windows_[0], &windows_[1]}, model_->config(), batch_options);
  }
  SageModel model_{nullptr};
  std::vector<SceneWindow> windows_;
  SceneBatch batch_;
};

TEST_F(SamplerFixture, CallsTheDenoiserOncePerReverseLevel) {
  SamplerOptions options;
  options.num_samples = 3;
  for (int stride : {10, 30, 100, 7}) {
    options.stride = stride;
    const int64_t before = model_->denoiser()->forward_calls();
    const SampleOutput out = SampleScenes(model_, batch_, options, 1);
    const int64_t expected = (100 + stride - 1) / stride;
    EXPECT_EQ(model_->denoiser()->forward_calls() - before, expected) << stride;
    EXPECT_EQ(out.denoiser_calls, expected);
  }
  options.stride = 10;
  options.two_stage = true;
  const int64_t before = model_->denoiser()->forward_calls();
  SampleScenes(model_, batch_, options, 1);
  EXPECT_EQ(model_->denoiser()->forward_calls() - before, 20);
}

TEST_F(SamplerFixture, SameSeedSameSamplesDifferentSeedsDiffer) {
  SamplerOptions options;
  options.num_samples = 4;
  const SampleOutput a = SampleScenes(model_, batch_, options, 42);
  const SampleOutput b = SampleScenes(model_, batch_, options, 42);
  const SampleOutput c = SampleScenes(model_, batch_, options, 43);
  ASSERT_EQ(a.samples.sizes(), (std::vector<int64_t>{4, 2, 5, kPredSteps, 2}));
  EXPECT_TRUE(torch::equal(a.samples, b.samples));
  EXPECT_TRUE(torch::equal(a.energy, b.energy));
  EXPECT_FALSE(torch::equal(a.samples, c.samples));
  EXPECT_TRUE(torch::isfinite(a.samples).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(a.energy).all().item<bool>());
  // Clean estimates are clamped, so the samples are too.
  EXPECT_LE(a.samples.abs().max().item<double>(), model_->config().norm.sample_clip);
  // Samples within one call differ from each other.
  EXPECT_FALSE(torch::equal(a.samples[0], a.samples[1]));
}

TEST_F(SamplerFixture, TwoStageKeepsTheStageOneEntitiesExactly) {
  SamplerOptions joint;
  joint.num_samples = 3;
  joint.guided = false;
  SamplerOptions two_stage = joint;
  two_stage.two_stage = true;
  two_stage.guided = true;
  const SampleOutput a = SampleScenes(model_, batch_, joint, 5);
  const SampleOutput b = SampleScenes(model_, batch_, two_stage, 5);
  const int64_t R = batch_.max_robots, E = batch_.max_entities;
  // Stage 1 is the unguided joint pass with the same noise; its entities are frozen.
  EXPECT_TRUE(torch::equal(a.samples.narrow(2, R, E), b.samples.narrow(2, R, E)));
  EXPECT_FALSE(torch::equal(a.samples.narrow(2, 0, R), b.samples.narrow(2, 0, R)));
}

TEST_F(SamplerFixture, GuidanceLowersTheEnergyOfTheSamples) {
  SamplerOptions unguided;
  unguided.num_samples = 8;
  unguided.guided = false;
  SamplerOptions guided = unguided;
  guided.guided = true;
  guided.guidance.lambda = 0.5;
  guided.guidance.step_clip = 0.5;
  const SampleOutput u = SampleScenes(model_, batch_, unguided, 9);
  const SampleOutput g = SampleScenes(model_, batch_, guided, 9);
  EXPECT_LT(g.energy.mean().item<double>(), u.energy.mean().item<double>());
  EXPECT_GT(g.guidance_ms, 0.0);
}

}  // namespace
}  // namespace sage

namespace sage {
namespace {

// The DDIM update by hand over two reverse levels (k = 100, 50), unguided: only the initial noise
// is drawn; the second level's input is sqrt(abar_50) S_hat + sqrt(1 - abar_50) eps~ with eps~
// the noise implied by S_100 and S_hat. The SPEC update differs from it (fresh noise).
TEST_F(SamplerFixture, DdimUpdateFollowsTheImpliedNoiseByHand) {
  SamplerOptions options;
  options.num_samples = 2;
  options.stride = 50;
  options.guided = false;
  options.compute_energy = false;
  options.update = ReverseUpdate::kDdim;
  const uint64_t seed = 17;
  const SampleOutput ddim = SampleScenes(model_, batch_, options, seed);
  options.update = ReverseUpdate::kSpec;
  const SampleOutput spec = SampleScenes(model_, batch_, options, seed);

  torch::NoGradGuard no_grad;
  const NoiseSchedule& schedule = model_->schedule();
  const double clip = model_->config().norm.sample_clip;
  const DenoiserContext context = model_->EncodeContext(batch_).Repeat(2);
  const int64_t N = 2 * batch_.num_scenes, A = batch_.num_agents();
  torch::Generator generator = at::detail::createCPUGenerator(seed);
  const torch::Tensor x100 = torch::randn({N, A, kPredSteps, 2}, generator);
  auto clean = [&](const torch::Tensor& x, int k) {
    const double ab = schedule.alpha_bar(k);
    const torch::Tensor level = torch::full({N}, k, torch::kInt64);
    const torch::Tensor eps = model_->denoiser()->forward(x, level, context);
    return ((x - std::sqrt(1.0 - ab) * eps) / std::sqrt(ab)).clamp(-clip, clip);
  };
  const torch::Tensor s100 = clean(x100, 100);
  const double ab100 = schedule.alpha_bar(100), ab50 = schedule.alpha_bar(50);
  const torch::Tensor implied = (x100 - std::sqrt(ab100) * s100) / std::sqrt(1.0 - ab100);
  const torch::Tensor x50 = std::sqrt(ab50) * s100 + std::sqrt(1.0 - ab50) * implied;
  const torch::Tensor expected = clean(x50, 50).view_as(ddim.samples);
  EXPECT_LT((ddim.samples - expected).abs().max().item<double>(), 1e-4);
  EXPECT_GT((spec.samples - expected).abs().max().item<double>(), 1e-2);
  EXPECT_EQ(ParseReverseUpdate(ToString(ReverseUpdate::kDdim), "x"), ReverseUpdate::kDdim);
  EXPECT_THROW(ParseReverseUpdate("euler", "planner.json"), ModelError);
  EXPECT_EQ(ReverseUpdateProblem("spec"), "");
  EXPECT_EQ(ReverseUpdateProblem("Spec"), "unknown sampler 'Spec' (known: spec, ddim)");
}

}  // namespace
}  // namespace sage
